/*
 * hw/trace.c — the text bus trace (docs/registers.md, "Trace").
 *
 * Writing: a head that declares every board, then one line per bus access,
 * formatted by hand because the driver may trace millions of accesses.
 * Replaying: line by line through one fixed buffer, so memory is bounded by
 * the boards the head declares, whatever the trace's length.
 */
#include "hw/trace.h"

#include <stdarg.h>
#include <string.h>

#define TRACE_MAGIC     "domeblend-trace"
#define TRACE_VERSION   "1"
#define TRACE_LINE_MAX  255  /* characters per line, without the newline */
#define TRACE_MAX_TOK   6    /* more than any statement has, to see extras */
#define TRACE_TOK_SHOW  "%.40s" /* how much of a bad token a message quotes */

#ifdef __GNUC__
#define TRACE_PRINTF(f, a) __attribute__((format(printf, f, a)))
#else
#define TRACE_PRINTF(f, a)
#endif

int trace_write_head(FILE *f, const trace_board_decl *boards, int n)
{
    if (!f || n < 0 || (n > 0 && !boards))
        return -1;
    if (fputs(TRACE_MAGIC " " TRACE_VERSION "\n", f) < 0)
        return -1;
    for (int i = 0; i < n; i++) {
        char line[64];
        wire_format_board(&boards[i], line, sizeof line);
        if (fputs(line, f) < 0)
            return -1;
    }
    return ferror(f) ? -1 : 0;
}

void trace_sink_file(void *ctx, char dir, uint16_t port, uint8_t value)
{
    /* "w 0xPPPP 0xVV\n": same bytes as fprintf("%c 0x%04X 0x%02X\n"). A
     * write error stays in the stream's error flag for the caller's ferror. */
    char line[WIRE_ACCESS_LEN];
    wire_format_access(line, dir, port, value);
    fwrite(line, 1, sizeof line, (FILE *)ctx);
}

/* ---- replay ---------------------------------------------------------- */

typedef struct {
    FILE *f;
    long lineno;
    char buf[TRACE_LINE_MAX + 1];
    char *tok[TRACE_MAX_TOK];
    int ntok;
} trace_reader;

TRACE_PRINTF(3, 4)
static int trace_fail(trace_error *err, long line, const char *fmt, ...)
{
    va_list ap;
    err->line = line;
    err->nomem = 0;
    va_start(ap, fmt);
    vsnprintf(err->msg, sizeof err->msg, fmt, ap);
    va_end(ap);
    return -1;
}

/* Next line into rd->buf (newline and a trailing CR removed). 1: a line,
 * 0: end of file, -1: error in err. */
static int trace_read_line(trace_reader *rd, trace_error *err)
{
    size_t n = 0;
    int c, any = 0;
    while ((c = getc(rd->f)) != EOF) {
        any = 1;
        if (c == '\n')
            break;
        if (c == '\0')
            return trace_fail(err, rd->lineno + 1, "NUL byte in line");
        if (n == TRACE_LINE_MAX)
            return trace_fail(err, rd->lineno + 1, "line longer than %d characters",
                              TRACE_LINE_MAX);
        rd->buf[n++] = (char)c;
    }
    if (c == EOF && ferror(rd->f))
        return trace_fail(err, rd->lineno + 1, "read error");
    if (!any)
        return 0;
    if (n > 0 && rd->buf[n - 1] == '\r')
        n--;
    rd->buf[n] = '\0';
    rd->lineno++;
    return 1;
}

/* Splits rd->buf at blanks, up to a '#' comment. */
static void trace_tokenize(trace_reader *rd)
{
    char *s = rd->buf;
    rd->ntok = 0;
    for (;;) {
        while (*s == ' ' || *s == '\t')
            s++;
        if (*s == '\0' || *s == '#')
            return;
        if (rd->ntok < TRACE_MAX_TOK)
            rd->tok[rd->ntok++] = s;
        while (*s && *s != ' ' && *s != '\t' && *s != '#')
            s++;
        if (*s == '#') {
            *s = '\0';
            return;
        }
        if (*s)
            *s++ = '\0';
    }
}

/* "board NAME 0xBASE W H": checks it (the wire's board line, and against
 * the boards before it), then builds and maps the board. */
static int trace_add_board(const trace_reader *rd, trace_replay *r, trace_error *err)
{
    long ln = rd->lineno;
    wire_board b;
    db_error e;
    if (wire_parse_board(rd->tok, rd->ntok, &b, &e) != DB_OK)
        return trace_fail(err, ln, "%s", e.msg);
    if (r->nboards >= ISA_MAX_DEVICES)
        return trace_fail(err, ln, "more than %d boards", ISA_MAX_DEVICES);
    r->decl[r->nboards] = b;
    if (wire_check_boards(r->decl, r->nboards + 1, &e) != DB_OK)
        return trace_fail(err, ln, "%s", e.msg);

    int i = r->nboards;
    char gerr[128];
    if (gc_init(&r->gc[i], b.w, b.h, gerr, sizeof gerr) < 0) {
        /* The size was checked above: what fails here is memory. */
        trace_fail(err, ln, "board %s: %s", b.name, gerr);
        err->nomem = 1;
        return -1;
    }
    r->nboards++;
    /* Cannot fail: the range was checked against every board above. */
    return gc_attach(&r->gc[i], &r->bus, b.base, r->decl[i].name) < 0
               ? trace_fail(err, ln, "board %s: cannot map its ports", b.name)
               : 0;
}

/* "w 0xPPPP 0xVV" / "r 0xPPPP 0xVV": replays one access. */
static int trace_do_access(const trace_reader *rd, trace_replay *r, trace_error *err)
{
    long ln = rd->lineno;
    if (rd->ntok < 3)
        return trace_fail(err, ln, "expected '%s 0xPPPP 0xVV'", rd->tok[0]);
    if (rd->ntok > 3)
        return trace_fail(err, ln, "unexpected '" TRACE_TOK_SHOW "' after the value", rd->tok[3]);
    uint16_t port;
    uint8_t value;
    db_error e;
    if (wire_parse_port(rd->tok[1], &port, &e) != DB_OK ||
        wire_parse_byte(rd->tok[2], &value, &e) != DB_OK)
        return trace_fail(err, ln, "%s", e.msg);

    if (rd->tok[0][0] == 'w') {
        isa_outb(&r->bus, port, value);
    } else if (isa_inb(&r->bus, port) != value) {
        if (r->read_mismatches++ == 0)
            r->first_mismatch_line = ln;
        const isa_mapping *m = isa_bus_owner(&r->bus, port);
        for (int i = 0; m && i < r->nboards; i++)
            if (m->dev == &r->gc[i])
                r->board_mismatches[i]++;
    }
    r->accesses++;
    return 0;
}

static int trace_is_access(const char *t)
{
    return (t[0] == 'w' || t[0] == 'r') && t[1] == '\0';
}

/* The statement on the current line; *phase: 0 before the magic line,
 * 1 in the board declarations, 2 once an access has been seen. */
static int trace_statement(const trace_reader *rd, trace_replay *r, int *phase, trace_error *err)
{
    const char *t0 = rd->tok[0];
    if (*phase == 0) {
        if (strcmp(t0, TRACE_MAGIC) != 0 || rd->ntok != 2)
            return trace_fail(err, rd->lineno, "expected '" TRACE_MAGIC " " TRACE_VERSION "'");
        if (strcmp(rd->tok[1], TRACE_VERSION) != 0)
            return trace_fail(err, rd->lineno,
                              "unsupported trace version '" TRACE_TOK_SHOW "' (expected "
                              TRACE_VERSION ")", rd->tok[1]);
        *phase = 1;
        return 0;
    }
    if (strcmp(t0, "board") == 0) {
        if (*phase == 2)
            return trace_fail(err, rd->lineno, "board line after the first access");
        return trace_add_board(rd, r, err);
    }
    if (!trace_is_access(t0))
        return trace_fail(err, rd->lineno,
                          *phase == 1 ? "expected 'board', 'w' or 'r'" : "expected 'w' or 'r'");
    if (*phase == 1) {
        if (r->nboards == 0)
            return trace_fail(err, rd->lineno, "no board declared");
        *phase = 2;
    }
    return trace_do_access(rd, r, err);
}

int trace_replay_file(FILE *f, trace_replay *out, trace_error *err)
{
    trace_error local;
    if (!err)
        err = &local;
    err->line = 0;
    err->msg[0] = '\0';
    memset(out, 0, sizeof *out);
    isa_bus_init(&out->bus);

    trace_reader rd = {.f = f, .lineno = 0};
    int phase = 0, rc;
    while ((rc = trace_read_line(&rd, err)) > 0) {
        trace_tokenize(&rd);
        if (rd.ntok == 0)
            continue; /* blank or comment */
        if ((rc = trace_statement(&rd, out, &phase, err)) < 0)
            break;
    }
    if (rc == 0 && phase == 0)
        rc = trace_fail(err, rd.lineno, "missing '" TRACE_MAGIC " " TRACE_VERSION "' head");
    else if (rc == 0 && out->nboards == 0)
        rc = trace_fail(err, rd.lineno, "no board declared");
    if (rc < 0) {
        trace_replay_free(out);
        return -1;
    }
    return 0;
}

void trace_replay_free(trace_replay *r)
{
    for (int i = 0; i < r->nboards; i++)
        gc_free(&r->gc[i]);
    r->nboards = 0;
    isa_bus_init(&r->bus); /* its mappings pointed at the freed boards */
}
