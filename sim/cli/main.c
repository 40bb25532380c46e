/*
 * sim/cli/main.c — the domeblend command: picks the subcommand and hands it the
 * rest of argv (docs/cli.md). Each subcommand parses its own
 * options, answers its own --help and returns its exit status (sim/cmd.h).
 */
#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "sim/cli/cmd.h"
#include "sim/io/atomic.h"

#ifndef DOMEBLEND_VERSION
#define DOMEBLEND_VERSION "unknown"
#endif

typedef struct {
    const char *name;
    int (*run)(int argc, char **argv);
} main_command;

static const main_command main_commands[] = {
    {"render", cmd_render},
    {"gen", cmd_gen},
    {"replay", cmd_replay},
    {"diff", cmd_diff},
    {"report", cmd_report},
    {"bench", cmd_bench},
};

static const char main_usage[] =
    "usage: domeblend render SCENE [-o DIR] [--poke span|pixel|auto] [--method M]\n"
    "                        [--trace FILE] [--input PNG|pattern] [--from OLD_SCENE] [--json]\n"
    "       domeblend gen [--raster N] [--fov DEG] [--radius PX] [--band DEG] [--step DEG]\n"
    "                     [--offset X,Y,Z] [--tilt DEG] [--drift DX,DY,ROT] [-o SCENE]\n"
    "       domeblend replay TRACE [-o DIR]\n"
    "       domeblend diff A.png B.png [-o DIFF.png]\n"
    "       domeblend report [-o DIR]\n"
    "       domeblend bench [--raster N] [--method M] [--ramp R]\n"
    "       domeblend --help | --version ; domeblend CMD --help\n"
    "\n"
    "Emulates the 1988 dome-simulator blend board, drives it with the\n"
    "intensity-blending algorithm and shows what board and dome display.\n"
    "Exit status: 0 success, 1 diff found differences, 2 bad input or usage,\n"
    "3 I/O or internal failure. See docs/cli.md.\n";

static const main_command *main_find(const char *name)
{
    for (size_t i = 0; i < sizeof main_commands / sizeof main_commands[0]; i++)
        if (!strcmp(main_commands[i].name, name))
            return &main_commands[i];
    return NULL;
}

/* Dispatches; the exit status before stdout is checked. */
static int main_dispatch(int argc, char **argv)
{
    if (argc < 2) {
        fputs(main_usage, stderr);
        return EXIT_BAD_INPUT;
    }
    const char *arg = argv[1];
    if (!strcmp(arg, "--help") || !strcmp(arg, "-h")) {
        fputs(main_usage, stdout);
        return EXIT_OK;
    }
    if (!strcmp(arg, "--version")) {
        puts("domeblend " DOMEBLEND_VERSION);
        return EXIT_OK;
    }
    /* "domeblend help CMD" is "domeblend CMD --help". */
    if (!strcmp(arg, "help")) {
        if (argc < 3) {
            fputs(main_usage, stdout);
            return EXIT_OK;
        }
        const main_command *c = main_find(argv[2]);
        if (!c) {
            cli_error("unknown command '%s'", argv[2]);
            fputs(main_usage, stderr);
            return EXIT_BAD_INPUT;
        }
        char *help_argv[] = {argv[2], "--help", NULL};
        return c->run(2, help_argv);
    }
    const main_command *c = main_find(arg);
    if (!c) {
        cli_error(arg[0] == '-' ? "unknown option '%s'" : "unknown command '%s'", arg);
        fputs(main_usage, stderr);
        return EXIT_BAD_INPUT;
    }
    return c->run(argc - 1, argv + 1);
}

int main(int argc, char **argv)
{
    /* An interrupted run removes what it staged (docs/cli.md, "Outputs"). */
    atomic_cleanup_on_signals();
    int rc = main_dispatch(argc, argv);
    /* Output that never reached its file (a full disk, a closed pipe) is a
     * failure even when the command itself succeeded. */
    if (fflush(stdout) != 0 || ferror(stdout)) {
        int e = errno ? errno : EIO;
        cli_error("stdout: %s", strerror(e));
        if (rc == EXIT_OK || rc == EXIT_DIFFERENT)
            rc = EXIT_IO;
    }
    return rc;
}
