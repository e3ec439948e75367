/* main.c: TEMPORARY entry point, replaced by the CLI. */
#include <stdio.h>
int main(void) { puts("eeh: not built yet"); return 1; }
