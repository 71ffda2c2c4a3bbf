/* publish.c - the tournament: run it, and serve its page read-only
 * (server_internal.h).
 *
 * "Run the tournament" is tow_competition_run over the submissions folder
 * into the publish folder: the same call, rules and house muscle as
 * `tow tournament DIR --out PUBLISH`, so the published page is the one that
 * command writes. One run at a time; uploads go on meanwhile (the field is
 * whatever is stored when it is read).
 *
 * /results/ serves the files of that folder and nothing else: index.html,
 * results.json, bracket.txt, matches/ *.mot and entries/ *.msl (the bytes
 * each entrant was judged by: the page links them), by name, each a regular file
 * opened relative to the folder without following a symlink. No listing,
 * no hidden file, no other folder. */
#include "server_internal.h"

#include "tow_report.h"

#include <errno.h>
#include <fcntl.h>
#include <jansson.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* The published page carries its own script (the animation), inline. */
#define CSP_RESULTS "default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; " \
                    "img-src data:; base-uri 'none'; form-action 'none'; frame-ancestors 'none'"

/* ---- Running it ---- */

enum MHD_Result tow_handle_tournament(struct MHD_Connection *c, tow_request *r)
{
    tow_srv *s = r->srv;
    if (pthread_mutex_trylock(&s->tournament_lock) != 0)
        return tow_respond_error(c, r, 409, "a tournament is running now; its page will be at "
                                            "/results/ when it is done");
    tow_srv_log(s, "tournament over %s into %s", s->opt->submissions_dir, s->opt->publish_dir);
    tow_competition_options opt;
    memset(&opt, 0, sizeof opt);
    opt.league = 0;
    opt.entries_dir = s->opt->submissions_dir;
    opt.out_dir = s->opt->publish_dir;
    opt.rules = &s->rules;
    opt.house_path = s->house_path;
    opt.seeding.kind = TOW_BRACKET_SEEDING_PULL;
    opt.threads = s->opt->threads > 0 ? s->opt->threads : 1;
    opt.motion = 1;
    opt.log = s->opt->log;
    opt.prog = "tow serve: tournament";
    /* The report's provenance: how this run was started (there is no
     * command line to record). */
    opt.command_line = "tow serve: the instructor's tournament button";
    tow_competition_result res;
    int rc = tow_competition_run(&opt, &res);
    if (s->opt->log)
        fflush(s->opt->log);
    tow_match_thread_done();
    pthread_mutex_unlock(&s->tournament_lock);
    int published = res.text != NULL;
    /* The champion's id is a file name of the folder: cleaned like every logged field. */
    char *champion = tow_utf8_clean(published ? (res.winner[0] ? res.winner : "none") : "");
    tow_srv_log(s, "tournament: %d entrants, %d do not play, %s%s", res.entrant_count,
                res.excluded_count, published ? "published, champion " : "not published",
                champion ? champion : "?");
    free(champion);
    enum MHD_Result out;
    if (!published) {
        out = tow_respond_error(c, r, 500, "the tournament could not be run; the server's log "
                                           "says why");
    } else if (r->api) {
        tow_json b = {0};
        json_t *o = tow_json_object(&b);
        tow_json_set(&b, o, "ok", json_boolean(rc == 0));
        tow_json_set(&b, o, "files", json_integer(res.file_count));
        tow_json_set(&b, o, "entrants", json_integer(res.entrant_count));
        tow_json_set(&b, o, "excluded", json_integer(res.excluded_count));
        tow_json_set(&b, o, "champion", res.winner[0] ? json_string(res.winner) : json_null());
        tow_json_set(&b, o, "page", json_string("/results/"));
        char *text = tow_json_dump(&b, o, JSON_INDENT(2));
        out = text ? tow_respond(c, r, 200, "json", text, strlen(text))
                   : tow_respond_error(c, r, 500, "out of memory");
        free(text);
    } else {
        /* After a POST, the browser goes to the page (303: with a GET). */
        static const char body[] = "The tournament is published at /results/.\n";
        const char *h[] = {"Location", "/results/", NULL};
        out = tow_respond_with(c, r, 303, "text", body, sizeof body - 1, h);
    }
    tow_competition_result_free(&res);
    return out;
}

/* ---- Serving it ---- */

/* One path component we publish: [A-Za-z0-9._-], not starting with '.'. */
static int plain_component(const char *s, size_t n)
{
    if (n == 0 || n > 255 || s[0] == '.')
        return 0;
    for (size_t i = 0; i < n; i++) {
        char ch = s[i];
        if (!((ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') ||
              ch == '.' || ch == '_' || ch == '-'))
            return 0;
    }
    return 1;
}

static const char *type_of(const char *name)
{
    const char *dot = strrchr(name, '.');
    if (dot && !strcmp(dot, ".html"))
        return "text/html; charset=utf-8";
    if (dot && !strcmp(dot, ".json"))
        return "application/json";
    return "text/plain; charset=utf-8";     /* .txt, .mot: never interpreted */
}

enum MHD_Result tow_handle_results(struct MHD_Connection *c, tow_request *r, const char *url)
{
    tow_srv *s = r->srv;
    if (!strcmp(url, "/results")) {
        static const char body[] = "The results are at /results/.\n";
        const char *h[] = {"Location", "/results/", NULL};
        return tow_respond_with(c, r, 301, "text", body, sizeof body - 1, h);
    }
    const char *rel = url + strlen("/results/");
    if (!*rel)
        rel = "index.html";
    const char *slash = strchr(rel, '/');
    const char *sub = NULL, *file = rel;
    size_t sub_len = 0;
    if (slash) {
        sub = rel;
        sub_len = (size_t)(slash - rel);
        file = slash + 1;
    }
    /* The two subfolders the tournament writes: its motion files, and the
     * entries the page links to. */
    int known_sub = sub && ((sub_len == strlen("matches") && !strncmp(sub, "matches", sub_len)) ||
                            (sub_len == strlen("entries") && !strncmp(sub, "entries", sub_len)));
    if ((sub && !known_sub) || strchr(file, '/') || !plain_component(file, strlen(file)))
        return tow_respond_error(c, r, 404, "no such file in the published results");
    int dfd = open(s->opt->publish_dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd < 0)
        return tow_respond_error(c, r, 404, "no tournament has been published yet");
    if (sub) {
        char subdir[16];
        snprintf(subdir, sizeof subdir, "%.*s", (int)sub_len, sub);
        int sfd = openat(dfd, subdir, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
        close(dfd);
        if (sfd < 0)
            return tow_respond_error(c, r, 404, "no such file in the published results");
        dfd = sfd;
    }
    int fd = openat(dfd, file, O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
    close(dfd);
    struct stat st;
    if (fd < 0 || fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        if (fd >= 0)
            close(fd);
        return tow_respond_error(c, r, 404, !strcmp(rel, "index.html")
                                                ? "no tournament has been published yet"
                                                : "no such file in the published results");
    }
    struct MHD_Response *resp = MHD_create_response_from_fd((uint64_t)st.st_size, fd);
    if (!resp) {
        close(fd);
        return MHD_NO;
    }
    int bad = MHD_add_response_header(resp, "Content-Type", type_of(file)) != MHD_YES;
    bad |= MHD_add_response_header(resp, "X-Content-Type-Options", "nosniff") != MHD_YES;
    bad |= MHD_add_response_header(resp, "X-Frame-Options", "DENY") != MHD_YES;
    bad |= MHD_add_response_header(resp, "Referrer-Policy", "no-referrer") != MHD_YES;
    bad |= MHD_add_response_header(resp, "Cache-Control", "no-cache") != MHD_YES;
    bad |= MHD_add_response_header(resp, "Content-Security-Policy", CSP_RESULTS) != MHD_YES;
    if (atomic_load(&s->stopping))
        bad |= MHD_add_response_header(resp, "Connection", "close") != MHD_YES;
    enum MHD_Result rc = bad ? MHD_NO : MHD_queue_response(c, 200, resp);
    MHD_destroy_response(resp);     /* closes fd once sent */
    if (rc == MHD_YES) {
        r->queued = 1;
        r->status = 200;
    }
    return rc;
}
