/* sim/cli/cli.c — what the subcommands share: messages, files, numbers. */
#include "sim/cli/cmd.h"
#include "sim/io/file.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define SCENE_FILE_MAX (64u << 20)  /* a scene is text; 64 MiB is absurd */

void cli_error(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("domeblend: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
}

int cli_exit(db_status st)
{
    switch (st) {
    case DB_OK: return EXIT_OK;
    case DB_ERR_INPUT: return EXIT_BAD_INPUT;
    case DB_ERR_NOMEM:
    case DB_ERR_IO: return EXIT_IO;
    }
    return EXIT_IO;
}

int cli_fail(const char *prefix, const db_error *err)
{
    if (prefix && *prefix)
        cli_error("%s: %s", prefix, err->msg);
    else
        cli_error("%s", err->msg);
    return cli_exit(err->status != DB_OK ? err->status : DB_ERR_IO);
}

int cli_load_scene(const char *path, scene *s, dome_optics *o)
{
    char *text;
    size_t len;
    if (file_read_all(path, SCENE_FILE_MAX, &text, &len) != 0) {
        int e = errno;
        cli_error("%s: %s", path, strerror(e));
        return e == ENOENT || e == EFBIG || e == EISDIR ? EXIT_BAD_INPUT : EXIT_IO;
    }
    db_error err;
    int rc = dome_optics_parse(text, len, s, o, &err);
    free(text);
    if (rc != 0 && err.status == DB_ERR_NOMEM) {
        cli_error("%s: out of memory", path);
        return EXIT_IO;
    }
    if (rc != 0) {
        if (err.field[0])
            cli_error("%s:%ld: %s: %s", path, err.line, err.field, err.msg);
        else
            cli_error("%s:%ld: %s", path, err.line, err.msg);
        return EXIT_BAD_INPUT;
    }
    return EXIT_OK;
}

int cli_parse_int(const char *opt, const char *text, long lo, long hi, long *out)
{
    char *end;
    errno = 0;
    long v = strtol(text ? text : "", &end, 0);
    if (!text || !*text || *end || errno) {
        cli_error("%s: '%s' is not a whole number", opt, text ? text : "");
        return -1;
    }
    if (v < lo || v > hi) {
        cli_error("%s: %ld is out of range %ld..%ld", opt, v, lo, hi);
        return -1;
    }
    *out = v;
    return 0;
}

int cli_parse_double(const char *opt, const char *text, double lo, double hi, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(text ? text : "", &end);
    if (!text || !*text || *end || errno || !isfinite(v)) {
        cli_error("%s: '%s' is not a number", opt, text ? text : "");
        return -1;
    }
    if (v < lo || v > hi) {
        cli_error("%s: %g is out of range %g..%g", opt, v, lo, hi);
        return -1;
    }
    *out = v;
    return 0;
}

int cli_make_dir_created(const char *dir, int parents, int *created)
{
    *created = 0;
    char path[4096];
    if (!*dir) {
        cli_error("(empty folder name): %s", strerror(ENOENT));
        return -1;
    }
    if (snprintf(path, sizeof path, "%s", dir) >= (int)sizeof path) {
        cli_error("%s: %s", dir, strerror(ENAMETOOLONG));
        return -1;
    }
    /* Each prefix ending before a '/', then the whole path: mkdir -p. */
    size_t n = strlen(path);
    size_t first = n;   /* one level: only the whole path */
    if (parents)
        first = 1;
    for (size_t i = first; i <= n; i++) {
        if (i < n && path[i] != '/')
            continue;
        char keep = path[i];
        path[i] = '\0';
        struct stat st;
        if (stat(path, &st) == 0) {
            if (!S_ISDIR(st.st_mode)) {
                cli_error("%s: not a directory", path);
                path[i] = keep;
                cli_remove_made_dir(dir, *created);
                *created = 0;
                return -1;
            }
        } else if (mkdir(path, 0777) == 0) {
            (*created)++;
        } else {
            cli_error("%s: %s", path, strerror(errno));
            path[i] = keep;
            cli_remove_made_dir(dir, *created);
            *created = 0;
            return -1;
        }
        path[i] = keep;
    }
    return 0;
}

void cli_remove_made_dir(const char *dir, int created)
{
    char path[4096];
    snprintf(path, sizeof path, "%s", dir);
    for (int k = 0; k < created; k++) {
        size_t n = strlen(path);
        while (n > 1 && path[n - 1] == '/')
            path[--n] = '\0';
        if (rmdir(path) != 0)
            return;
        char *slash = strrchr(path, '/');
        if (!slash)
            return;
        *slash = '\0';
    }
}

int cli_make_dir(const char *dir, int parents)
{
    int created;
    return cli_make_dir_created(dir, parents, &created);
}

int cli_parse_doubles(const char *cmd, const char *opt, const char *text, int n,
                      const char *what, double lo, double hi, double *v)
{
    char buf[256];
    if (strlen(text) >= sizeof buf) {
        cli_error("%s: %s: value too long", cmd, opt);
        return -1;
    }
    strcpy(buf, text);
    char *part = buf;
    for (int k = 0; k < n; k++) {
        char *comma = strchr(part, ',');
        if ((k < n - 1) != (comma != NULL)) {
            cli_error("%s: %s: '%s' is not %s", cmd, opt, text, what);
            return -1;
        }
        if (comma)
            *comma = '\0';
        if (cli_parse_double(opt, part, lo, hi, &v[k]) != 0)
            return -1;
        if (comma)
            part = comma + 1;
    }
    return 0;
}

int cli_parse_method(const char *opt, const char *text, blend_method *m)
{
    for (int k = BLEND_QUADRANT; k <= BLEND_NORMAL; k++)
        if (strcmp(text, scene_method_name((blend_method)k)) == 0) {
            *m = (blend_method)k;
            return 0;
        }
    cli_error("%s: '%s' is not quadrant, octant or normal", opt, text);
    return -1;
}
