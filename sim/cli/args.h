/*
 * sim/cli/args.h — the option scanner of the subcommands with a few plain
 * options (diff, replay): "-o VALUE"-style options, positional arguments,
 * "--help" / "-h", and "--" to end the options. Messages go out as
 * "domeblend: CMD: ...".
 */
#ifndef DOMEBLEND_SIM_ARGS_H
#define DOMEBLEND_SIM_ARGS_H

/* An option that takes the next argument as its value. */
typedef struct {
    const char *name;       /* "-o" */
    const char **value;     /* set to the argument that follows */
    const char *what;       /* for "-o needs a folder": "a folder" */
} args_opt;

#define ARGS_GO_ON (-1)     /* args_scan: the command goes on */

/* Scans argv[1..argc) (argv[0] is the command): options of opts[0..nopts),
 * positional arguments into pos[0..maxpos) ("-" alone is positional, for
 * stdin), *npos their number. Returns ARGS_GO_ON; or the exit status the
 * command returns at once: EXIT_OK after printing usage on stdout for
 * --help, EXIT_BAD_INPUT after a message (unknown option, missing value,
 * fewer than minpos or more than maxpos positional arguments). */
int args_scan(int argc, char **argv, const char *usage, const args_opt *opts, int nopts,
              const char **pos, int minpos, int maxpos, int *npos);

#endif
