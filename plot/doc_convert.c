/* doc_convert.c - a Markdown document converted by pandoc (tow_plot.h):
 * `tow report --format docx`. pandoc runs as a checked subprocess
 * ($TOW_PANDOC, default "pandoc"), its exit status and its output checked,
 * so a missing program is an error that says what to install. */
#include "tow_plot.h"
#include "tow_util.h"

#include <errno.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

extern char **environ;

int doc_convert(const char *cmd, const char *md_path, const char *resource_dir,
                const char *format, char **out, long *len)
{
    *out = NULL;
    *len = 0;
    const char *tmp = getenv("TMPDIR");
    char dir[512], target[600], res[4200], to[64];
    snprintf(dir, sizeof dir, "%s/tow_doc_XXXXXX", tmp && *tmp ? tmp : "/tmp");
    if (!mkdtemp(dir)) {
        fprintf(stderr, "tow %s: cannot create a temporary folder for pandoc: %s\n", cmd,
                strerror(errno));
        return -1;
    }
    snprintf(target, sizeof target, "%s/out.%s", dir, format);
    snprintf(res, sizeof res, "--resource-path=%s", resource_dir);
    snprintf(to, sizeof to, "--to=%s", format);
    const char *prog = getenv("TOW_PANDOC");
    if (!prog || !*prog)
        prog = "pandoc";
    /* Raw HTML and LaTeX in the student's Markdown are text, not markup. */
    char *argv[] = {(char *)prog, "--from=markdown-raw_html-raw_tex", to, res, "--output",
                    target, (char *)md_path, NULL};
    pid_t pid;
    int err = posix_spawnp(&pid, prog, NULL, NULL, argv, environ);
    if (err) {
        fprintf(stderr, "tow %s: cannot start '%s' (%s) for the %s file: install pandoc "
                        "(Debian: apt-get install pandoc; scripts/install-deps), set "
                        "TOW_PANDOC, or leave %s out of --format\n", cmd, prog, strerror(err),
                format, format);
        rmdir(dir);
        return -1;
    }
    int status;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) {
            fprintf(stderr, "tow %s: waiting for pandoc: %s\n", cmd, strerror(errno));
            status = -1;
            break;
        }
    char why[256];
    int rc = -1;
    if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
        fprintf(stderr, "tow %s: pandoc failed on %s (its messages are above)\n", cmd, md_path);
    else if (tow_read_file(target, 1L << 28, out, len, why, sizeof why) != 0)
        fprintf(stderr, "tow %s: pandoc wrote no %s file (%s)\n", cmd, format, why);
    else if (*len < 1)
        fprintf(stderr, "tow %s: pandoc wrote an empty %s file\n", cmd, format);
    else
        rc = 0;
    if (rc) {
        free(*out);
        *out = NULL;
    }
    unlink(target);
    rmdir(dir);
    return rc;
}
