/*
 * sim/io/atomic.h — output files that appear whole or not at all: written to a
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

/* A set of outputs that appear together or not at all: written into a
 * staging folder DIR/.domeblend-stage.XXXXXX, then renamed into DIR one by
 * one at commit (each rename atomic; the set is as good as the file system
 * makes a run of renames). Older outputs in DIR stay untouched until then. */
typedef struct {
    char dir[4096];
    char stage[4096];
} atomic_dir;

/* Creates the staging folder inside dir (which must exist). 0, or -1 with err. */
int atomic_dir_open(atomic_dir *d, const char *dir, char *err, size_t errlen);
/* The staging folder: write the outputs here. */
const char *atomic_dir_stage(const atomic_dir *d);
/* Renames every file of the stage into dir and removes the stage. 0, or -1
 * with err. */
int atomic_dir_commit(atomic_dir *d, char *err, size_t errlen);
/* Removes the stage and everything in it; dir untouched. */
void atomic_dir_abort(atomic_dir *d);

#endif
