/* cli_util.c - see cli_util.h. */
#include "cli_util.h"

#include <errno.h>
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

const char *cli_value(const char *cmd, int argc, char **argv, int *i)
{
    if (*i + 1 >= argc) {
        fprintf(stderr, "tow %s: %s needs a value\n", cmd, argv[*i]);
        return NULL;
    }
    return argv[++*i];
}

void cli_free_models(tow_muscle *models, int count)
{
    for (int i = 0; models && i < count; i++)
        tow_muscle_free(&models[i]);
    free(models);
}

int cli_load_one_muscle(const char *path, tow_muscle *out, tow_diag_list *diag)
{
    tow_muscle *models = NULL;
    int n = cli_load_models(path, &models, diag);
    if (n == 1) {
        *out = models[0]; /* the model moves; only the array is freed */
        free(models);
        return 0;
    }
    if (n >= 0)
        tow_diag_add(diag, TOW_DIAG_ERROR, path, 0,
                     "expected exactly one muscle besides defaultmuscle, found %d", n);
    cli_free_models(models, n > 0 ? n : 0);
    return -1;
}

int cli_load_models(const char *path, tow_muscle **models, tow_diag_list *diag)
{
    *models = NULL;
    tow_msl_file file;
    if (tow_msl_read(path, &file, diag) != 0) {
        tow_msl_free(&file);
        return -1;
    }
    int n = file.muscle_count;
    tow_muscle *m = calloc(n > 0 ? (size_t)n : 1, sizeof *m);
    if (!m) {
        tow_diag_add(diag, TOW_DIAG_ERROR, path, 0, "out of memory");
        tow_msl_free(&file);
        return -1;
    }
    int built = 0, bad = 0;
    for (int i = 0; i < n; i++) {
        if (tow_model_build(&file.muscles[i], &m[built], diag) == 0)
            built++;
        else
            bad = 1;
    }
    tow_msl_free(&file);
    if (bad) {
        cli_free_models(m, built);
        return -1;
    }
    *models = m;
    return built;
}
