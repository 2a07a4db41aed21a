/* gen_num.c - number formatting shared by the generators (gen.h). */
#include <stdio.h>
#include <stdlib.h>

#include "gen.h"

const char *num(double x)
{
    static char ring[16][32];
    static unsigned next = 0;
    char *buf = ring[next++ % 16u];
    if (x == 0.0) {
        x = 0.0; /* no "-0" */
    }
    for (int prec = 1; prec <= 17; prec++) {
        snprintf(buf, sizeof ring[0], "%.*g", prec, x);
        if (strtod(buf, NULL) == x) {
            break;
        }
    }
    return buf;
}
