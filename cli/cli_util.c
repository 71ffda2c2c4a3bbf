/* cli_util.c - see cli_util.h. */
#include "cli_util.h"
#include "tow_util.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int cli_double(const char *cmd, const char *opt, const char *text, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(text, &end);
    if (end == text || *end || errno == ERANGE || !isfinite(v)) {
        fprintf(stderr, "tow %s: %s expects a number, found '%s'\n", cmd, opt, text);
        return -1;
    }
    *out = v;
    return 0;
}

int cli_long(const char *cmd, const char *opt, const char *text, long lo, long hi, long *out)
{
    char *end;
    errno = 0;
    long v = strtol(text, &end, 10);
    if (end == text || *end || errno == ERANGE || v < lo || v > hi) {
        fprintf(stderr, "tow %s: %s expects a whole number from %ld to %ld, found '%s'\n", cmd,
                opt, lo, hi, text);
        return -1;
    }
    *out = v;
    return 0;
}

int cli_int(const char *cmd, const char *opt, const char *text, int lo, int hi, int *out)
{
    long v;
    if (cli_long(cmd, opt, text, lo, hi, &v))
        return -1;
    *out = (int)v;
    return 0;
}

int cli_text(const char *cmd, const char *opt, const char *v, const char **out)
{
    if (!*v) {
        fprintf(stderr, "tow %s: %s needs a non-empty value\n", cmd, opt);
        return -1;
    }
    *out = v;
    return 0;
}

int cli_word(const char *cmd, const char *opt, const char *v, const char *first,
             const char *second, int *out)
{
    if (strcmp(v, first) && strcmp(v, second)) {
        fprintf(stderr, "tow %s: %s takes %s or %s, found '%s'\n", cmd, opt, first, second, v);
        return -1;
    }
    *out = !strcmp(v, first);
    return 0;
}

void cli_diag(tow_diag_list *diag)
{
    tow_diag_print(diag, stderr);
    tow_diag_free(diag);
}

int tow_cli_load_rules(const char *prog, const char *path, tow_rules *out)
{
    tow_diag_list diag = {0};
    int rc = tow_rules_load(path, out, &diag);
    if (rc < 0 && diag.count == 1 && !diag.items[0].file) {
        fprintf(stderr, "%s: %s\n", prog, diag.items[0].message);   /* no default file */
    } else if (rc < 0) {
        fprintf(stderr, "%s: the rules file cannot be used:\n", prog);
        tow_diag_print(&diag, stderr);
    }
    tow_diag_free(&diag);
    if (rc < 0)
        tow_rules_free(out);
    return rc;
}

void cli_getopt_reset(void)
{
    opterr = 0;
    optind = 0;
}

void cli_bad_option(const char *cmd, int c, int argc, char **argv)
{
    cli_bad_option_among(cmd, c, argc, argv, NULL);
}

void cli_bad_option_among(const char *cmd, int c, int argc, char **argv,
                          const struct option *opts)
{
    const char *arg = optind >= 1 && optind <= argc ? argv[optind - 1] : "";
    if (c == ':') {
        tow_print_line(stderr, "tow %s: %s needs a value; see 'tow %s --help'", cmd, arg, cmd);
        return;
    }
    if (optopt) {
        tow_print_line(stderr, "tow %s: unknown option '-%c'; see 'tow %s --help'", cmd, optopt,
                       cmd);
        return;
    }
    /* "--otu" or "--otu=x": the name typed, without dashes and value */
    char typed[128];
    const char *name = !strncmp(arg, "--", 2) ? arg + 2 : arg;
    snprintf(typed, sizeof typed, "%.*s", (int)strcspn(name, "="), name);
    tow_suggestion s;
    tow_suggest_init(&s, typed);
    for (int i = 0; opts && opts[i].name; i++)
        tow_suggest_consider(&s, opts[i].name);
    if (s.best)
        tow_print_line(stderr, "tow %s: unknown option '%s' (did you mean '--%s'?); see 'tow %s "
                       "--help'", cmd, arg, s.best, cmd);
    else
        tow_print_line(stderr, "tow %s: unknown option '%s'; see 'tow %s --help'", cmd, arg,
                       cmd);
}

/* Does a word need quotes for a shell to read it back as one word? */
static int needs_quotes(const char *w)
{
    if (!*w)
        return 1;
    for (const char *p = w; *p; p++)
        if (!strchr("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_./:=,+@%", *p))
            return 1;
    return 0;
}

/* Append s to buf (of size), never past its end. */
static void append(char *buf, size_t size, size_t *len, const char *s)
{
    while (*s && *len + 1 < size)
        buf[(*len)++] = *s++;
    buf[*len] = '\0';
}

/* word with an absolute path (the word, or the value after its first '=')
 * cut to its file name, into cut (of size): "/home/ann/subs/" is "subs",
 * "--rules=/home/ann/r.txt" is "--rules=r.txt". */
static const char *cut_path(const char *word, char *cut, size_t size)
{
    const char *eq = strchr(word, '=');
    const char *path = word[0] == '/' ? word : eq && eq[1] == '/' ? eq + 1 : NULL;
    if (!path)
        return word;
    size_t n;
    const char *name = tow_path_file_name(path, &n);
    snprintf(cut, size, "%.*s%.*s", (int)(path - word), word, (int)n, name);
    return cut;
}

void cli_command_line(char *buf, size_t size, int argc, char **argv, const char *drop,
                      int cut_paths)
{
    size_t len = 0, drop_len = drop ? strlen(drop) : 0;
    if (size == 0)
        return;
    buf[0] = '\0';
    append(buf, size, &len, "tow");
    for (int i = 0; i < argc; i++) {
        const char *w = argv[i];
        if (drop && i > 0 && !strcmp(w, drop)) {
            i++; /* and its value */
            continue;
        }
        if (drop && i > 0 && !strncmp(w, drop, drop_len) && w[drop_len] == '=')
            continue;
        char cut[4096];
        if (cut_paths)
            w = cut_path(w, cut, sizeof cut);
        append(buf, size, &len, " ");
        if (!needs_quotes(w)) {
            append(buf, size, &len, w);
            continue;
        }
        append(buf, size, &len, "'");
        for (const char *p = w; *p; p++) {
            char c[2] = {*p, '\0'};
            append(buf, size, &len, *p == '\'' ? "'\\''" : c);
        }
        append(buf, size, &len, "'");
    }
}
