/* sim/cli.c — what the subcommands share: messages, files, numbers. */
#include "sim/cmd.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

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

int cli_read_file(const char *path, size_t max, char **buf, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return -1;
    size_t cap = 4096, n = 0;
    char *b = malloc(cap + 1);
    if (!b) {
        fclose(f);
        errno = ENOMEM;
        return -1;
    }
    for (;;) {
        if (n == cap) {
            if (cap >= max) {
                free(b);
                fclose(f);
                errno = EFBIG;
                return -1;
            }
            size_t ncap = cap * 2 > max ? max : cap * 2;
            char *nb = realloc(b, ncap + 1);
            if (!nb) {
                free(b);
                fclose(f);
                errno = ENOMEM;
                return -1;
            }
            b = nb;
            cap = ncap;
        }
        errno = 0;
        size_t got = fread(b + n, 1, cap - n, f);
        n += got;
        if (got == 0)
            break;
    }
    /* fread's errno says why (EISDIR for a folder: bad input, not I/O). */
    int bad = ferror(f), e = errno;
    fclose(f);
    if (bad) {
        free(b);
        errno = e ? e : EIO;
        return -1;
    }
    b[n] = '\0';
    *buf = b;
    *len = n;
    return 0;
}

int cli_load_scene(const char *path, scene *s)
{
    char *text;
    size_t len;
    if (cli_read_file(path, SCENE_FILE_MAX, &text, &len) != 0) {
        int e = errno;
        cli_error("%s: %s", path, strerror(e));
        return e == ENOENT || e == EFBIG || e == EISDIR ? EXIT_BAD_INPUT : EXIT_IO;
    }
    blend_error err;
    int rc = scene_parse(text, len, s, &err);
    free(text);
    if (rc != 0) {
        if (err.field[0])
            cli_error("%s:%d: %s: %s", path, err.line, err.field, err.msg);
        else
            cli_error("%s:%d: %s", path, err.line, err.msg);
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

int cli_make_dir(const char *dir)
{
    struct stat st;
    if (stat(dir, &st) == 0) {
        if (S_ISDIR(st.st_mode))
            return 0;
        cli_error("%s: not a directory", dir);
        return -1;
    }
    if (mkdir(dir, 0777) != 0) {
        cli_error("%s: %s", dir, strerror(errno));
        return -1;
    }
    return 0;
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
