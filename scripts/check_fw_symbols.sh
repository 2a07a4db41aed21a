#!/usr/bin/env bash
# scripts/check_fw_symbols.sh OBJ... - fail if a firmware core object references the heap or
# stdio. The pure cores (docs/DESIGN.md §2) may not allocate or do I/O; this is checked on the
# compiled objects, so a call hidden behind a macro is caught too.
set -euo pipefail
FORBIDDEN='malloc|calloc|realloc|free|aligned_alloc|posix_memalign|printf|fprintf|sprintf|snprintf|vprintf|vfprintf|vsnprintf|puts|fputs|putchar|fputc|putc|fwrite|fread|fopen|fclose|fflush|fgets|fgetc|getchar|scanf|fscanf|sscanf|perror|stdout|stderr|stdin|exit|abort'
if [[ $# -eq 0 ]]; then
  echo "fw-symbols: FAILED: no firmware objects given (nothing would be checked)"
  exit 1
fi
bad=0
for obj in "$@"; do
  if [[ ! -f "$obj" ]]; then
    echo "fw-symbols: FAILED: $obj was not built"
    exit 1
  fi
  syms=$(nm -u "$obj" | awk '{print $NF}' | grep -xE "($FORBIDDEN)" || true)
  if [[ -n "$syms" ]]; then
    echo "firmware object $obj references: $(echo $syms)"
    bad=1
  fi
done
if [[ $bad -ne 0 ]]; then
  echo "fw-symbols: FAILED (the firmware cores must not allocate or do I/O)"
  exit 1
fi
echo "fw-symbols: $# firmware objects checked, none references malloc/free/stdio"
