/* cmd_roster.c - `tow roster NAME... > roster.txt`: a roster for `tow serve`.
 *
 * One line per student, NAME TOKEN, each token fresh from getrandom
 * (server/roster.c: 144 bits, base64url). Options only; the tokens and the
 * name rules are the library's. */
#include "cli_util.h"
#include "commands.h"
#include "tow_entry.h"
#include "tow_server.h"

#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <string.h>

#define PROG "tow roster"

static void usage(FILE *out)
{
    fprintf(out,
            "usage: tow roster [--instructor-token-file F] NAME... > roster.txt\n\n"
            "Print a roster for `tow serve`: one line per student, NAME TOKEN, each token\n"
            "%d random characters (%d bits from getrandom, base64url: safe in URLs and\n"
            "headers). NAME becomes the student's entry NAME.msl: 1 to %d letters,\n"
            "digits, '_', '-' and '.' (not first). Give each student their own line\n"
            "(e.g. by mail); keep the file private (chmod 600 roster.txt).\n\n"
            "  --instructor-token-file F  also write a fresh instructor token to F\n"
            "                             (created with mode 600; never overwritten)\n"
            "  --help                     this text\n\n"
            "Exit status: 0 written, 2 a bad or repeated name, F exists, or no randomness.\n",
            TOW_TOKEN_CHARS, 8 * TOW_TOKEN_BYTES, TOW_STORE_NAME_MAX);
}

/* A fresh instructor token as the new file path. 0, or -1 after saying why. */
static int write_instructor(const char *path)
{
    tow_token_file_status st = tow_token_file_create(path);
    if (st == TOW_TOKEN_FILE_NO_RANDOM)
        fprintf(stderr, PROG ": the system gives no randomness (getrandom: %s)\n",
                strerror(errno));
    else if (st == TOW_TOKEN_FILE_OPEN)
        fprintf(stderr, PROG ": --instructor-token-file %s: %s\n", path,
                errno == EEXIST ? "exists (remove it first to make a new token)"
                                : strerror(errno));
    else if (st == TOW_TOKEN_FILE_WRITE)
        fprintf(stderr, PROG ": cannot write %s: %s\n", path, strerror(errno));
    return st == TOW_TOKEN_FILE_OK ? 0 : -1;
}

int cmd_roster(int argc, char **argv)
{
    static const struct option opts[] = {
        {"instructor-token-file", required_argument, NULL, 'i'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    const char *instructor = NULL;
    int c;
    cli_getopt_reset();
    while ((c = getopt_long(argc, argv, ":h", opts, NULL)) != -1) {
        switch (c) {
        case 'i': instructor = optarg; break;
        case 'h': usage(stdout); return 0;
        default:
            cli_bad_option_among("roster", c, argc, argv, opts);
            return 2;
        }
    }
    if (optind >= argc) {
        fprintf(stderr, PROG ": no names given\n");
        usage(stderr);
        return 2;
    }
    /* Every name is checked before anything is written. */
    for (int i = optind; i < argc; i++) {
        if (!tow_store_name_valid(argv[i])) {
            fprintf(stderr, PROG ": '%s' is not a name: 1 to %d letters, digits, '_', '-' and "
                            "'.' (not first)\n", argv[i], TOW_STORE_NAME_MAX);
            return 2;
        }
        for (int k = optind; k < i; k++)
            if (!strcmp(argv[k], argv[i])) {
                fprintf(stderr, PROG ": %s is named twice\n", argv[i]);
                return 2;
            }
    }
    if (instructor && write_instructor(instructor) != 0)
        return 2;
    printf("# tow serve roster: NAME TOKEN, one student a line. Keep it private.\n");
    for (int i = optind; i < argc; i++) {
        char tok[TOW_TOKEN_CHARS + 1];
        if (tow_token_generate(tok) != 0) {
            fprintf(stderr, PROG ": the system gives no randomness (getrandom: %s)\n",
                    strerror(errno));
            return 2;
        }
        printf("%s %s\n", argv[i], tok);
        memset(tok, 0, sizeof tok);
    }
    if (fflush(stdout) != 0) {
        fprintf(stderr, PROG ": cannot write the roster: %s\n", strerror(errno));
        return 2;
    }
    return 0;
}
