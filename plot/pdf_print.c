/* pdf_print.c - a page printed to PDF by headless Chromium (tow_plot.h). */
#include "tow_plot.h"
#include "tow_util.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

extern char **environ;

#define PRINT_TIMEOUT_S 120     /* a Chromium that has not printed by then is stopped */

/* Remove a folder Chromium filled (its profile), one level of recursion at a time. */
static void remove_tree(const char *path)
{
    DIR *d = opendir(path);
    if (d) {
        struct dirent *e;
        while ((e = readdir(d))) {
            if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
                continue;
            char sub[4096];
            snprintf(sub, sizeof sub, "%s/%s", path, e->d_name);
            struct stat st;
            if (lstat(sub, &st) == 0 && S_ISDIR(st.st_mode))
                remove_tree(sub);
            else
                unlink(sub);
        }
        closedir(d);
    }
    rmdir(path);
}

static const char *find_chromium(void)
{
    const char *env = getenv("TOW_CHROMIUM");
    if (env && *env)
        return env;
    static const char *const names[] = {"/usr/bin/chromium", "/usr/bin/chromium-browser"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
        if (access(names[i], X_OK) == 0)
            return names[i];
    return "chromium";
}

int pdf_print(const char *cmd, const char *html_path, char **pdf, long *len)
{
    *pdf = NULL;
    *len = 0;
    const char *tmp = getenv("TMPDIR");
    char dir[512];
    snprintf(dir, sizeof dir, "%s/tow_pdf_XXXXXX", tmp && *tmp ? tmp : "/tmp");
    if (!mkdtemp(dir)) {
        fprintf(stderr, "tow %s: cannot create a temporary folder for Chromium: %s\n", cmd,
                strerror(errno));
        return -1;
    }
    char profile[600], out[600], print_arg[700], profile_arg[700], url[4200];
    snprintf(profile, sizeof profile, "%s/profile", dir);
    snprintf(out, sizeof out, "%s/page.pdf", dir);
    snprintf(print_arg, sizeof print_arg, "--print-to-pdf=%s", out);
    snprintf(profile_arg, sizeof profile_arg, "--user-data-dir=%s", profile);
    snprintf(url, sizeof url, "file://%s", html_path);
    const char *prog = find_chromium();
    /* --no-sandbox: Chromium refuses to run as root with its sandbox, and it
     * loads only our own offline page (its CSP forbids every fetch). The
     * virtual time budget lets the page's script draw its figures first. */
    char *argv[] = {(char *)prog, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                    "--no-first-run", "--disable-background-networking",
                    "--disable-component-update", "--disable-sync", profile_arg,
                    "--no-pdf-header-footer", "--virtual-time-budget=10000", print_arg, url, NULL};
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
    pid_t pid;
    int err = posix_spawnp(&pid, prog, &fa, NULL, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    if (err) {
        fprintf(stderr, "tow %s: cannot start Chromium ('%s': %s) for the PDF: install it "
                        "(Debian: apt-get install chromium), set TOW_CHROMIUM, or use --no-pdf\n",
                cmd, prog, strerror(err));
        remove_tree(dir);
        return -1;
    }
    int status = 0, done = 0;
    for (int waited_ms = 0; !done; waited_ms += 100) {
        pid_t r = waitpid(pid, &status, WNOHANG);
        if (r == pid) {
            done = 1;
        } else if (r < 0 && errno != EINTR) {
            break;
        } else if (waited_ms >= PRINT_TIMEOUT_S * 1000) {
            kill(pid, SIGKILL);
            waitpid(pid, &status, 0);
            fprintf(stderr, "tow %s: Chromium did not print the PDF within %d s; stopped it\n",
                    cmd, PRINT_TIMEOUT_S);
            remove_tree(dir);
            return -1;
        } else {
            struct timespec ts = {0, 100 * 1000 * 1000};
            nanosleep(&ts, NULL);
        }
    }
    char why[256];
    int rc = -1;
    if (!done || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
        fprintf(stderr, "tow %s: Chromium failed to print %s (%s %d)\n", cmd, html_path,
                done && WIFEXITED(status) ? "exit status" : "signal",
                done && WIFEXITED(status) ? WEXITSTATUS(status) : WIFSIGNALED(status) ? WTERMSIG(status) : 0);
    else if (tow_read_file(out, 1L << 28, pdf, len, why, sizeof why) != 0)
        fprintf(stderr, "tow %s: Chromium wrote no PDF (%s)\n", cmd, why);
    else if (*len < 5 || memcmp(*pdf, "%PDF-", 5) != 0)
        fprintf(stderr, "tow %s: what Chromium wrote is not a PDF\n", cmd);
    else
        rc = 0;
    if (rc) {
        free(*pdf);
        *pdf = NULL;
    }
    remove_tree(dir);
    return rc;
}
