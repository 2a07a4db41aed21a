/* gen.h - the generators of tools/urdfgen (see urdfgen.c). */
#ifndef URDFGEN_GEN_H
#define URDFGEN_GEN_H

/* Shortest decimal that reads back as the same double (exact and legible); one of a ring of
 * static buffers, enough for the longest printf of a generator. */
const char *num(double x);
/* tools/panda_facts.py on stdout. */
void print_python_facts(void);
/* tools/hrc_channels.py on stdout. */
void print_python_channels(void);

#endif
