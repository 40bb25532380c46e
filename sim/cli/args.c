/* sim/cli/args.c — the option scanner of diff and replay (sim/args.h). */
#include "sim/cli/args.h"

#include <stdio.h>
#include <string.h>

#include "sim/cli/cmd.h"

static const args_opt *args_find(const args_opt *opts, int nopts, const char *s)
{
    for (int i = 0; i < nopts; i++)
        if (!strcmp(opts[i].name, s))
            return &opts[i];
    return NULL;
}

int args_scan(int argc, char **argv, const char *usage, const args_opt *opts, int nopts,
              const char **pos, int minpos, int maxpos, int *npos)
{
    const char *cmd = argv[0];
    int options = 1;
    *npos = 0;
    for (int i = 1; i < argc; i++) {
        const char *s = argv[i];
        const args_opt *o = options ? args_find(opts, nopts, s) : NULL;
        if (options && (!strcmp(s, "--help") || !strcmp(s, "-h"))) {
            fputs(usage, stdout);
            return EXIT_OK;
        } else if (o) {
            if (i + 1 >= argc) {
                cli_error("%s: %s needs %s", cmd, s, o->what);
                return EXIT_BAD_INPUT;
            }
            *o->value = argv[++i];
        } else if (options && !strcmp(s, "--")) {
            options = 0;
        } else if (options && s[0] == '-' && s[1]) {
            cli_error("%s: unknown option '%s' (see domeblend %s --help)", cmd, s, cmd);
            return EXIT_BAD_INPUT;
        } else if (*npos < maxpos) {
            pos[(*npos)++] = s;
        } else {
            cli_error("%s: too many arguments ('%s')", cmd, s);
            return EXIT_BAD_INPUT;
        }
    }
    if (*npos < minpos) {
        cli_error("%s: missing arguments (see domeblend %s --help)", cmd, cmd);
        return EXIT_BAD_INPUT;
    }
    return ARGS_GO_ON;
}
