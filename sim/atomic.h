/*
 * sim/atomic.h — output files that appear whole or not at all: written to a
 * temporary name in the target folder, flushed, then renamed.
 *
 * Every err message begins with the target's path and ends with strerror
 * ("out/A.png: rename: Is a directory"), ready for cli_error("%s", err).
 */
#ifndef DOMEBLEND_SIM_ATOMIC_H
#define DOMEBLEND_SIM_ATOMIC_H

#include <stddef.h>
#include <stdio.h>

typedef struct {
    FILE *f;
    char path[4096];
    char tmp[4096];
} atomic_file;

/* Opens a temporary file beside path. 0, or -1 with err. */
int atomic_open(atomic_file *a, const char *path, char *err, size_t errlen);
/* Flushes, closes and renames onto path. 0, or -1 with err (the temporary
 * is then removed and path untouched). */
int atomic_commit(atomic_file *a, char *err, size_t errlen);
/* Closes and removes the temporary; path untouched. */
void atomic_abort(atomic_file *a);

#endif
