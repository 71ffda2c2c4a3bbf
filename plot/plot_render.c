/* plot_render.c - figures through gnuplot (tow_plot.h). */
#include "tow_plot.h"

#include <dirent.h>
#include <errno.h>
#include <spawn.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

extern char **environ;

int plot_begin(plot_session *s, const char *cmd)
{
    memset(s, 0, sizeof *s);
    s->cmd = cmd;
    s->keep = 0;
    const char *tmp = getenv("TMPDIR");
    if (!tmp || !*tmp)
        tmp = "/tmp";
    snprintf(s->dir, sizeof s->dir, "%s/tow_plot_XXXXXX", tmp);
    if (!mkdtemp(s->dir)) {
        fprintf(stderr, "tow %s: cannot create a temporary folder in %s for the plot data: %s "
                        "(set TMPDIR to a writable folder)\n", cmd, tmp, strerror(errno));
        s->dir[0] = '\0';
        return -1;
    }
    return 0;
}

void plot_palette(FILE *out)
{
    /* Okabe and Ito's colour-blind-safe set without its yellow, darkest first. */
    static const char *const colours[PLOT_PALETTE_SIZE] = {
        "#0072b2", "#d55e00", "#009e73", "#000000", "#cc79a7", "#882255", "#56b4e9", "#e69f00"};
    for (int i = 0; i < PLOT_PALETTE_SIZE; i++)
        fprintf(out, "set linetype %d lc rgb '%s' lw 2\n", i + 1, colours[i]);
    fprintf(out, "set linetype cycle %d\n", PLOT_PALETTE_SIZE);
}

void plot_path(const plot_session *s, const char *name, char *buf, size_t n)
{
    snprintf(buf, n, "%s/%s", s->dir, name);
}

void plot_quote(FILE *out, const char *str)
{
    fputc('\'', out);
    for (const char *p = str; *p; p++) {
        if (*p == '\'')
            fputc('\'', out);
        fputc(*p, out);
    }
    fputc('\'', out);
}

/* Run gnuplot on a script file; 0 when it exited with status 0, 1 when it
 * ran and failed (its script is worth keeping), -1 when it could not be
 * started at all (not installed: the folder holds nothing to look at). */
static int run_gnuplot(const plot_session *s, const char *script)
{
    const char *prog = getenv("TOW_GNUPLOT");
    if (!prog || !*prog)
        prog = "gnuplot";
    char *argv[] = {(char *)prog, (char *)script, NULL};
    pid_t pid;
    int err = posix_spawnp(&pid, prog, NULL, NULL, argv, environ);
    if (err) {
        if (err == ENOENT)
            fprintf(stderr, "tow %s: '%s' not found: install gnuplot (Debian: apt-get install "
                            "gnuplot-nox) or set TOW_GNUPLOT to its path\n", s->cmd, prog);
        else
            fprintf(stderr, "tow %s: cannot start '%s': %s\n", s->cmd, prog, strerror(err));
        return -1;
    }
    int status;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) {
            fprintf(stderr, "tow %s: waiting for gnuplot: %s\n", s->cmd, strerror(errno));
            return -1;
        }
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0)
        return 0;
    if (WIFEXITED(status))
        fprintf(stderr, "tow %s: gnuplot failed (exit status %d) on %s; its messages are above\n",
                s->cmd, WEXITSTATUS(status), script);
    else
        fprintf(stderr, "tow %s: gnuplot was killed by signal %d on %s\n", s->cmd,
                WIFSIGNALED(status) ? WTERMSIG(status) : 0, script);
    return 1;
}

static int non_empty(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0;
}

/* Write the rendered file tmp as final (a name in dest->dir, or a path). */
static int publish(const plot_session *s, const char *tmp, const char *final,
                   const plot_dest *dest)
{
    char *data = NULL, err[256];
    long len = 0;
    if (tow_read_file(tmp, 1L << 28, &data, &len, err, sizeof err) != 0) {
        fprintf(stderr, "tow %s: gnuplot's %s cannot be read: %s\n", s->cmd, tmp, err);
        return -1;
    }
    tow_diag_list diag = {0};
    char kept[4400] = "";
    int rc = dest->dir ? tow_outdir_write(dest->dir, final, data, (size_t)len, &diag)
                       : tow_write_file(final, data, (size_t)len, dest->policy, kept,
                                        sizeof kept, NULL, &diag);
    tow_diag_print(&diag, stderr);
    tow_diag_free(&diag);
    if (rc == 0 && kept[0])
        fprintf(stderr, "tow %s: %s existed: kept as %s\n", s->cmd, final, kept);
    free(data);
    return rc;
}

void plot_strip_extension(char *prefix)
{
    size_t n = strlen(prefix);
    if (n > 4 && (!strcmp(prefix + n - 4, ".png") || !strcmp(prefix + n - 4, ".svg")))
        prefix[n - 4] = '\0';
}

int plot_render(plot_session *s, const char *name, const plot_dest *dest, int width, int height,
                const char *body)
{
    char script[300], png[300], svg[300], final_png[4096], final_svg[4096];
    plot_path(s, "plot.gp", script, sizeof script);
    plot_path(s, "figure.png", png, sizeof png);
    plot_path(s, "figure.svg", svg, sizeof svg);
    if (snprintf(final_png, sizeof final_png, "%s.png", name) >= (int)sizeof final_png ||
        snprintf(final_svg, sizeof final_svg, "%s.svg", name) >= (int)sizeof final_svg) {
        fprintf(stderr, "tow %s: output name too long: %s\n", s->cmd, name);
        return -1;
    }
    FILE *f = fopen(script, "w");
    if (!f) {
        fprintf(stderr, "tow %s: cannot write %s: %s\n", s->cmd, script, strerror(errno));
        return -1;
    }
    /* noenhanced: column names like muscle_2_force must not turn into subscripts. */
    fprintf(f, "set terminal pngcairo size %d,%d noenhanced font 'sans,10' background rgb 'white'\n"
               "set output ", width, height);
    plot_quote(f, png);
    fprintf(f, "\nreset\n%s\nunset output\n", body);
    fprintf(f, "set terminal svg size %d,%d noenhanced font 'sans,10' background rgb 'white'\n"
               "set output ", width, height);
    plot_quote(f, svg);
    fprintf(f, "\nreset\n%s\nunset output\n", body);
    if (fclose(f)) {
        fprintf(stderr, "tow %s: cannot write %s: %s\n", s->cmd, script, strerror(errno));
        return -1;
    }
    int ran = run_gnuplot(s, script);
    if (ran > 0) {
        s->keep = 1;
        fprintf(stderr, "tow %s: the script and its data are kept in %s\n", s->cmd, s->dir);
    }
    if (ran)        /* gnuplot missing: plot_end removes the folder */
        return -1;
    if (!non_empty(png) || !non_empty(svg)) {
        fprintf(stderr, "tow %s: gnuplot exited normally but wrote no figure (%s, %s)\n", s->cmd,
                png, svg);
        return -1;
    }
    return publish(s, png, final_png, dest) || publish(s, svg, final_svg, dest) ? -1 : 0;
}

void plot_end(plot_session *s)
{
    if (!s->dir[0] || s->keep)
        return;
    DIR *d = opendir(s->dir);
    if (d) {
        struct dirent *e;
        char path[600];
        while ((e = readdir(d)))
            if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) {
                snprintf(path, sizeof path, "%s/%s", s->dir, e->d_name);
                unlink(path);
            }
        closedir(d);
    }
    rmdir(s->dir);
    s->dir[0] = '\0';
}

/* The script fig->body writes, in memory (caller frees), or NULL. */
static char *figure_body(const plot_figure *fig, const char *const *paths)
{
    char *body = NULL;
    size_t size = 0;
    FILE *f = open_memstream(&body, &size);
    if (!f)
        return NULL;
    fig->body(f, paths, fig->ctx);
    if (fclose(f) != 0) {
        free(body);
        return NULL;
    }
    return body;
}

int plot_figure_render(const plot_figure *fig, const char *name, const plot_dest *dest)
{
    plot_session ps;
    if (plot_begin(&ps, fig->cmd))
        return -2;
    char buf[PLOT_FIGURE_FILES_MAX][300];
    const char *paths[PLOT_FIGURE_FILES_MAX];
    FILE *out[PLOT_FIGURE_FILES_MAX] = {NULL};
    int n = fig->file_count < PLOT_FIGURE_FILES_MAX ? fig->file_count : PLOT_FIGURE_FILES_MAX;
    int bad = 0, rc = -2;
    for (int i = 0; i < n; i++) {
        plot_path(&ps, fig->files[i], buf[i], sizeof buf[i]);
        paths[i] = buf[i];
        bad |= !(out[i] = fopen(buf[i], "w"));
    }
    if (!bad)
        bad = fig->data(out, fig->ctx) != 0;
    for (int i = 0; i < n; i++)
        bad |= out[i] && fclose(out[i]) != 0;
    char *body = NULL;
    if (bad)
        fprintf(stderr, "tow %s: cannot write the plot data in %s\n", fig->cmd, ps.dir);
    else if (!(body = figure_body(fig, paths)))
        fprintf(stderr, "tow %s: out of memory\n", fig->cmd);
    else
        rc = plot_render(&ps, name, dest, fig->width_px, fig->height_px, body) ? -1 : 0;
    free(body);
    plot_end(&ps);
    return rc;
}
