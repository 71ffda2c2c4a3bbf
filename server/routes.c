/* routes.c - the request handler MHD calls (server_internal.h).
 *
 * MHD calls the handler once when the headers are in, once per piece of
 * body, and once more when the request has arrived whole. The first call
 * refuses what can be refused before any body is read (unknown path, wrong
 * method, a declared body over the limit, a wrong Bearer token, a closed
 * deadline), so a refused upload costs the server nothing. The body goes
 * through MHD's post processor (multipart/form-data or urlencoded), keeping
 * only the fields `file` and `token`, bounded. The last call decides who is
 * asking and passes the request to its handler.
 *
 * The access log has a line per request: time, client, method, the path
 * (only the paths we serve: a mistyped URL could hold a token), status,
 * who, duration, every field through util's one cleaner. Never a header,
 * a token or a body. Refusals an attacker can repeat at will (503 over
 * the per-address limit, 429 while an address waits after failed logins)
 * are counted and said once a second instead (server.c). */
#include "server_internal.h"

#include <arpa/inet.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <time.h>

#define POST_BUFFER_BYTES 16384     /* MHD's post processor buffer (its advice: 32 KiB or so) */

/* ---- Which route ---- */

static tow_route route_of(const char *url, int *api)
{
    static const struct {
        const char *path;           /* the URL path */
        tow_route route;            /* what it is */
        int api;                    /* 1: JSON answers */
    } table[] = {
        {"/", TOW_ROUTE_HOME, 0},
        {"/submit", TOW_ROUTE_SUBMIT, 0},
        {"/api/submit", TOW_ROUTE_SUBMIT, 1},
        {"/me", TOW_ROUTE_STUDENT, 0},
        {"/api/me", TOW_ROUTE_STUDENT, 1},
        {"/instructor", TOW_ROUTE_CLASS, 0},
        {"/api/class", TOW_ROUTE_CLASS, 1},
        {"/instructor/tournament", TOW_ROUTE_TOURNAMENT, 0},
        {"/api/tournament", TOW_ROUTE_TOURNAMENT, 1},
        {"/edit", TOW_ROUTE_EDIT, 0},
        {"/api/try", TOW_ROUTE_TRY, 1},
        {"/api/start", TOW_ROUTE_TRY_START, 1},
    };
    for (size_t i = 0; i < sizeof table / sizeof table[0]; i++)
        if (!strcmp(url, table[i].path)) {
            *api = table[i].api;
            return table[i].route;
        }
    *api = !strncmp(url, "/api/", 5);
    if (!strcmp(url, "/results") || !strncmp(url, "/results/", 9))
        return TOW_ROUTE_RESULTS;
    if (!strncmp(url, "/assets/", 8))
        return TOW_ROUTE_EDIT_ASSET;
    return TOW_ROUTE_NOT_FOUND;
}

/* Does the route take this method? GET routes take HEAD too. */
static int method_ok(tow_route route, const char *method)
{
    int get = !strcmp(method, "GET") || !strcmp(method, "HEAD");
    int post = !strcmp(method, "POST");
    switch (route) {
    case TOW_ROUTE_HOME:
    case TOW_ROUTE_RESULTS:
    case TOW_ROUTE_EDIT:
    case TOW_ROUTE_EDIT_ASSET:
    case TOW_ROUTE_TRY_START:
        return get;
    case TOW_ROUTE_SUBMIT:
    case TOW_ROUTE_TOURNAMENT:
    case TOW_ROUTE_TRY:
        return post;
    case TOW_ROUTE_STUDENT:
    case TOW_ROUTE_CLASS:
        return get || post;     /* GET with a Bearer token, POST from the page's form */
    default:
        return 1;
    }
}

static int needs_token(tow_route route)
{
    return route == TOW_ROUTE_SUBMIT || route == TOW_ROUTE_STUDENT || route == TOW_ROUTE_CLASS ||
           route == TOW_ROUTE_TOURNAMENT || route == TOW_ROUTE_TRY || route == TOW_ROUTE_TRY_START;
}

/* ---- The body ---- */

static enum MHD_Result on_field(void *cls, enum MHD_ValueKind kind, const char *key,
                                const char *filename, const char *content_type,
                                const char *transfer_encoding, const char *data, uint64_t off,
                                size_t size)
{
    tow_request *r = cls;
    /* The upload's own file name is never used: the roster name is the
     * submission name, so no name a client sends can become a path. */
    if (!strcmp(key, "file")) {
        /* A part's first piece has offset 0 (MHD may first give it empty,
         * so offset 0 after an empty piece may be the same part); offset 0
         * after a piece that had bytes starts another part. Two files in
         * one upload are refused, never joined into one entry. (An empty
         * part before a file joins nothing: the file alone is judged.) */
        if (!r->has_file || (off == 0 && r->file_end > 0))
            r->file_parts++;
        r->file_end = (size_t)off + size;
        r->has_file = 1;
        if (r->file.len + size > (size_t)r->srv->opt->max_body_bytes)
            r->too_big = 1;
        else if (size > 0)
            tow_strbuf_add(&r->file, data, size);
    } else if (!strcmp(key, "set") || !strcmp(key, "opponent")) {
        tow_strbuf *dst = key[0] == 's' ? &r->set : &r->opponent;
        if (dst->len + size > (size_t)r->srv->opt->max_body_bytes)
            r->too_big = 1;
        else if (size > 0)
            tow_strbuf_add(dst, data, size);
    } else if (!strcmp(key, "token") && !r->bearer) {
        if (r->token_len + size > TOW_FIELD_TOKEN_MAX) {
            r->token_bad = 1;
        } else {
            memcpy(r->token + r->token_len, data, size);
            r->token_len += size;
            r->token[r->token_len] = '\0';
        }
    }
    return MHD_YES;
}

/* ---- Tokens ---- */

/* The Authorization header: 0 none, 1 a Bearer token (copied to r), -1 malformed. */
static int bearer_token(struct MHD_Connection *c, tow_request *r)
{
    const char *h = MHD_lookup_connection_value(c, MHD_HEADER_KIND, "Authorization");
    if (!h)
        return 0;
    if (strncasecmp(h, "Bearer ", 7))
        return -1;
    h += 7;
    while (*h == ' ')
        h++;
    size_t n = strlen(h);
    while (n > 0 && h[n - 1] == ' ')
        n--;
    if (n == 0 || n > TOW_FIELD_TOKEN_MAX)
        return -1;
    memcpy(r->token, h, n);
    r->token[n] = '\0';
    r->token_len = n;
    r->bearer = 1;
    return 1;
}

#define TOW_WHO_WAIT (-3)           /* not looked up: the address waits after failed logins */

/* Who holds the token, unless the client's address must wait after failed
 * logins (then TOW_WHO_WAIT, and *retry_s). A token nobody holds counts as
 * a failed login of the address. Checked, looked up and counted under one
 * lock, so parallel guesses wait like consecutive ones. */
static int login(tow_request *r, const char *token, size_t len, double *retry_s)
{
    tow_srv *s = r->srv;
    tow_addr *a = r->conn ? r->conn->addr : NULL;
    pthread_mutex_lock(&s->lock);
    double now = tow_now_s();
    int who = TOW_WHO_WAIT;
    if (tow_login_allowed(a, now, retry_s)) {
        who = tow_roster_lookup(&s->roster, token, len);
        if (who == TOW_WHO_NOBODY)
            tow_login_failed(a, now);
    }
    pthread_mutex_unlock(&s->lock);
    return who;
}

static int who_asks(tow_request *r, double *retry_s)
{
    if (r->token_len == 0 && !r->token_bad)
        return TOW_WHO_NOBODY;      /* no token: not a failed login */
    if (r->token_bad)               /* longer than any token: a wrong one */
        return login(r, "", 0, retry_s);
    /* A browser's form may add a newline or blanks around a pasted token. */
    size_t a = 0, n = r->token_len;
    while (a < n && (r->token[a] == ' ' || r->token[a] == '\r' || r->token[a] == '\n'))
        a++;
    while (n > a && (r->token[n - 1] == ' ' || r->token[n - 1] == '\r' || r->token[n - 1] == '\n'))
        n--;
    return login(r, r->token + a, n - a, retry_s);
}

/* 429 to an address that must wait after failed logins. Counted, and said
 * on the log once a second with the other refusals, not a line each. */
static enum MHD_Result refuse_login(struct MHD_Connection *c, tow_request *r, double retry_s)
{
    char msg[240], after[32];
    long secs = (long)retry_s + 1;
    snprintf(after, sizeof after, "%ld", secs);
    snprintf(msg, sizeof msg, "too many wrong tokens from your address: try again in %ld s "
             "(ask the instructor if you lost your token; nothing was read or stored)", secs);
    const char *h[] = {"Retry-After", after, NULL};
    atomic_fetch_add(&r->srv->refused_429, 1);
    r->quiet = 1;
    return tow_respond_error_with(c, r, 429, msg, h);
}

static void forget_token(tow_request *r)
{
    memset(r->token, 0, sizeof r->token);
    r->token_len = 0;
}

/* ---- Deadline and rate ---- */

static int deadline_passed(const tow_srv *s)
{
    return s->opt->has_deadline && time(NULL) > s->opt->deadline;
}

static enum MHD_Result refuse_deadline(struct MHD_Connection *c, tow_request *r)
{
    char msg[200];
    snprintf(msg, sizeof msg, "the deadline was %s: submissions are closed, nothing was "
             "stored (ask the instructor if you think this is wrong)", r->srv->deadline_text);
    return tow_respond_error(c, r, 403, msg);
}

/* Take one upload (view 0) or one view of the versions (view 1: /me,
 * /api/me; a bucket of its own at the same rate, so looking never costs an
 * upload) from the student's bucket: 1 allowed, 0 refused (then *retry_s
 * says when the next one is). */
static int rate_allows(tow_srv *s, int student, double *retry_s, int view)
{
    pthread_mutex_lock(&s->lock);
    tow_student *st = &s->roster.students[student];
    int ok = tow_rate_take(view ? &st->view_tokens : &st->rate_tokens,
                           view ? &st->view_updated_s : &st->rate_updated_s,
                           s->opt->rate_per_minute, tow_now_s(), retry_s);
    pthread_mutex_unlock(&s->lock);
    return ok;
}

static enum MHD_Result refuse_rate(struct MHD_Connection *c, tow_request *r, double retry_s,
                                   int view)
{
    char msg[200], after[32];
    long secs = (long)retry_s + 1;
    snprintf(after, sizeof after, "%ld", secs);
    if (view)
        snprintf(msg, sizeof msg, "too many looks at your versions: at most %d a minute; try "
                 "again in %ld s (your entries are unchanged)", r->srv->opt->rate_per_minute,
                 secs);
    else
        snprintf(msg, sizeof msg, "too many uploads: at most %d a minute per student; try "
                 "again in %ld s (nothing was stored)", r->srv->opt->rate_per_minute, secs);
    const char *h[] = {"Retry-After", after, NULL};
    return tow_respond_error_with(c, r, 429, msg, h);
}

/* ---- Dispatch, once the request is whole ---- */

static enum MHD_Result dispatch(struct MHD_Connection *c, tow_request *r, const char *url)
{
    tow_srv *s = r->srv;
    if (r->too_big) {
        char msg[160];
        snprintf(msg, sizeof msg, "the upload is larger than %ld bytes; an entry is a small "
                 "text file (nothing was stored)", s->opt->max_body_bytes);
        return tow_respond_error(c, r, 413, msg);
    }
    if (r->route == TOW_ROUTE_HOME)
        return tow_handle_home(c, r);
    if (r->route == TOW_ROUTE_RESULTS)
        return tow_handle_results(c, r, url);
    if (r->route == TOW_ROUTE_EDIT || r->route == TOW_ROUTE_EDIT_ASSET)
        return tow_handle_edit_page(c, r, url);
    if (r->malformed)
        return tow_respond_error(c, r, 400, "the form could not be read (send "
                                            "multipart/form-data, as a browser or curl -F does)");
    int sent_token = r->token_len > 0 || r->token_bad;
    double wait_s = 0;
    int who = who_asks(r, &wait_s);
    forget_token(r);
    if (who == TOW_WHO_WAIT)
        return refuse_login(c, r, wait_s);
    if (who == TOW_WHO_NOBODY)
        return tow_respond_error(c, r, 401, sent_token
                                                ? "this token is not on the roster: check it "
                                                  "(ask the instructor for yours)"
                                                : "no token: send your token (the form's token "
                                                  "field, or Authorization: Bearer TOKEN)");
    snprintf(r->who, sizeof r->who, "%s",
             who == TOW_WHO_INSTRUCTOR ? "(instructor)" : s->roster.students[who].name);
    switch (r->route) {
    case TOW_ROUTE_SUBMIT:
        if (who == TOW_WHO_INSTRUCTOR)
            return tow_respond_error(c, r, 403, "the instructor's token does not submit "
                                                "entries; use a student's token");
        if (deadline_passed(s))
            return refuse_deadline(c, r);
        if (!r->has_file)
            return tow_respond_error(c, r, 400, "no file: send the entry as the form field "
                                                "'file' (multipart/form-data)");
        if (r->file_parts > 1)
            return tow_respond_error(c, r, 400, "more than one file in one upload: send one "
                                                "entry, as the one form field 'file' (nothing "
                                                "was stored)");
        double retry_s;
        if (!rate_allows(s, who, &retry_s, 0))
            return refuse_rate(c, r, retry_s, 0);
        return tow_handle_submit(c, r, who);
    case TOW_ROUTE_STUDENT:
        if (who == TOW_WHO_INSTRUCTOR)
            return tow_respond_error(c, r, 403, "this is a student's page; the instructor's "
                                                "is /instructor");
        double view_retry_s;
        if (!rate_allows(s, who, &view_retry_s, 1))
            return refuse_rate(c, r, view_retry_s, 1);
        return tow_handle_student(c, r, who);
    case TOW_ROUTE_TRY:
    case TOW_ROUTE_TRY_START:
        if (who == TOW_WHO_INSTRUCTOR)
            return tow_respond_error(c, r, 403, "the editor tries a student's entry; use a "
                                                "student's token");
        return r->route == TOW_ROUTE_TRY ? tow_handle_try(c, r, who)
                                         : tow_handle_try_start(c, r, who);
    case TOW_ROUTE_CLASS:
    case TOW_ROUTE_TOURNAMENT:
        if (who != TOW_WHO_INSTRUCTOR)
            return tow_respond_error(c, r, 403, s->roster.has_instructor
                                                    ? "only the instructor's token opens this"
                                                    : "this server runs without an instructor "
                                                      "(start it with --instructor-token-file)");
        return r->route == TOW_ROUTE_CLASS ? tow_handle_class(c, r) : tow_handle_tournament(c, r);
    default:
        return tow_respond_error(c, r, 404, "no such page");
    }
}

/* ---- The first call: refuse early, or get ready for the body ---- */

static enum MHD_Result first_call(struct MHD_Connection *c, tow_request *r, const char *method)
{
    tow_srv *s = r->srv;
    if (atomic_load(&s->stopping))
        return tow_respond_error(c, r, 503, "the server is stopping; try again in a minute");
    if (r->conn && r->conn->over_cap) {
        /* Past this address's share: an answer, not a reset, then closed.
         * Counted and said once a second, not a log line each. */
        char msg[240], after[16];
        snprintf(after, sizeof after, "%d", TOW_SERVER_RETRY_AFTER_S);
        snprintf(msg, sizeof msg, "too many connections from your address at once (more than "
                 "%d): try again in %d s", s->opt->per_ip, TOW_SERVER_RETRY_AFTER_S);
        const char *h[] = {"Retry-After", after, "Connection", "close", NULL};
        atomic_fetch_add(&s->refused_503, 1);
        r->quiet = 1;
        return tow_respond_error_with(c, r, 503, msg, h);
    }
    if (r->route == TOW_ROUTE_NOT_FOUND)
        return tow_respond_error(c, r, 404, "no such page (the upload form is at /)");
    if (!method_ok(r->route, method))
        return tow_respond_error(c, r, 405, r->route == TOW_ROUTE_SUBMIT
                                                ? "send the entry with POST"
                                                : "this method is not served here");
    const char *cl = MHD_lookup_connection_value(c, MHD_HEADER_KIND, "Content-Length");
    if (cl) {
        char *end;
        unsigned long long n = strtoull(cl, &end, 10);
        if (end != cl && n > (unsigned long long)s->opt->max_body_bytes) {
            r->too_big = 1;
            return dispatch(c, r, "");      /* 413 before reading a byte of it */
        }
    }
    if (needs_token(r->route)) {
        double wait_s = 0;
        pthread_mutex_lock(&s->lock);
        int allowed = tow_login_allowed(r->conn ? r->conn->addr : NULL, tow_now_s(), &wait_s);
        pthread_mutex_unlock(&s->lock);
        if (!allowed)
            return refuse_login(c, r, wait_s);      /* before a byte of the body */
    }
    int b = needs_token(r->route) ? bearer_token(c, r) : 0;
    if (b < 0) {
        forget_token(r);
        return tow_respond_error(c, r, 401, "the Authorization header must be "
                                            "'Bearer TOKEN'");
    }
    if (b > 0) {
        /* Known already: refuse a wrong token or a closed deadline before the body. */
        double wait_s = 0;
        int who = login(r, r->token, r->token_len, &wait_s);
        if (who == TOW_WHO_WAIT) {
            forget_token(r);
            return refuse_login(c, r, wait_s);
        }
        if (who == TOW_WHO_NOBODY) {
            forget_token(r);
            return tow_respond_error(c, r, 401, "this token is not on the roster: check it "
                                                "(ask the instructor for yours)");
        }
        if (r->route == TOW_ROUTE_SUBMIT && who >= 0 && deadline_passed(s)) {
            snprintf(r->who, sizeof r->who, "%s", s->roster.students[who].name);
            forget_token(r);
            return refuse_deadline(c, r);
        }
    }
    /* A body is a form; only an upload must have one (the instructor's
     * button and the pages may be a bare POST with a Bearer token). */
    const char *ct = MHD_lookup_connection_value(c, MHD_HEADER_KIND, "Content-Type");
    if (r->post && (ct || r->route == TOW_ROUTE_SUBMIT)) {
        r->pp = MHD_create_post_processor(c, POST_BUFFER_BYTES, on_field, r);
        if (!r->pp)
            return tow_respond_error(c, r, 415, "send a form: multipart/form-data with the "
                                                "field 'file' (curl -F file=@my.msl), or "
                                                "urlencoded");
    }
    return MHD_YES;
}

/* ---- The handler ---- */

/* A field of the log line: through the one cleaner (util's
 * tow_utf8_clean), so no client byte can end the line, start a fake one or
 * drive the terminal; cut to size. */
static void log_field(char *dst, size_t size, const char *text)
{
    char *clean = tow_utf8_clean(text);
    snprintf(dst, size, "%s", clean ? clean : "?");
    free(clean);
}

/* The method as logged: one of HTTP's, or "(other method)" (a method is
 * the client's free text, and could be anything, a token included). */
static void log_method(char *dst, size_t size, const char *method)
{
    static const char *const known[] = {"GET", "HEAD", "POST", "PUT", "DELETE", "OPTIONS",
                                        "PATCH", "TRACE", "CONNECT"};
    for (size_t i = 0; i < sizeof known / sizeof known[0]; i++)
        if (!strcmp(method, known[i])) {
            log_field(dst, size, method);
            return;
        }
    log_field(dst, size, "(other method)");
}

/* The path as logged: only a route we serve. An unknown path, and a
 * /results/ path that named no published file, are "(unknown path)": the
 * client chose those bytes, and a mistyped URL could hold a token. */
static void log_path(char *dst, size_t size, const tow_request *r)
{
    int served = r->route != TOW_ROUTE_NOT_FOUND &&
                 (r->route != TOW_ROUTE_RESULTS ||
                  (r->queued && (r->status == 200 || r->status == 301)));
    log_field(dst, size, served ? r->path : "(unknown path)");
}

enum MHD_Result tow_route_request(void *cls, struct MHD_Connection *c, const char *url,
                                  const char *method, const char *version,
                                  const char *upload_data, size_t *upload_data_size,
                                  void **con_cls)
{
    tow_srv *s = cls;
    tow_request *r = *con_cls;
    if (!r) {
        if (!(r = calloc(1, sizeof *r)))
            return MHD_NO;
        r->srv = s;
        r->started_s = tow_now_s();
        r->route = route_of(url, &r->api);
        r->post = !strcmp(method, "POST");
        log_method(r->method, sizeof r->method, method);
        snprintf(r->path, sizeof r->path, "%s", r->route == TOW_ROUTE_NOT_FOUND ? "" : url);
        snprintf(r->who, sizeof r->who, "-");
        const union MHD_ConnectionInfo *ci =
            MHD_get_connection_info(c, MHD_CONNECTION_INFO_SOCKET_CONTEXT);
        r->conn = ci ? ci->socket_context : NULL;
        if (r->conn) {
            pthread_mutex_lock(&s->lock);
            r->conn->headers_in = 1;    /* the header timeout is met */
            pthread_mutex_unlock(&s->lock);
        }
        *con_cls = r;
        atomic_fetch_add(&s->in_flight, 1);
        return first_call(c, r, method);
    }
    if (r->queued) {            /* answered early: the rest of the body is not ours */
        *upload_data_size = 0;
        return MHD_YES;
    }
    if (*upload_data_size > 0) {
        r->body_bytes += (long)*upload_data_size;
        if (r->body_bytes > s->opt->max_body_bytes)
            r->too_big = 1;     /* read on and drop, then answer 413 (the reaper bounds it) */
        else if (r->pp && !r->malformed &&
                 MHD_post_process(r->pp, upload_data, *upload_data_size) != MHD_YES)
            r->malformed = 1;   /* answered 400 once the body is in */
        *upload_data_size = 0;
        return MHD_YES;
    }
    if (r->conn) {
        pthread_mutex_lock(&s->lock);
        r->conn->receiving = 0;    /* arrived whole: the reaper lets it be */
        pthread_mutex_unlock(&s->lock);
    }
    return dispatch(c, r, url);
}

void tow_route_completed(void *cls, struct MHD_Connection *c, void **con_cls,
                         enum MHD_RequestTerminationCode toe)
{
    tow_srv *s = cls;
    tow_request *r = *con_cls;
    const union MHD_ConnectionInfo *ci =
        MHD_get_connection_info(c, MHD_CONNECTION_INFO_SOCKET_CONTEXT);
    tow_conn *conn = ci ? ci->socket_context : NULL;
    if (conn) {
        pthread_mutex_lock(&s->lock);
        conn->request_started_s = tow_now_s();     /* the next request's clock starts now */
        conn->receiving = 1;
        conn->headers_in = 0;
        pthread_mutex_unlock(&s->lock);
    }
    if (!r)
        return;
    char addr[INET6_ADDRSTRLEN] = "?";
    const union MHD_ConnectionInfo *ai =
        MHD_get_connection_info(c, MHD_CONNECTION_INFO_CLIENT_ADDRESS);
    if (ai && ai->client_addr) {
        const struct sockaddr *sa = ai->client_addr;
        if (sa->sa_family == AF_INET)
            inet_ntop(AF_INET, &((const struct sockaddr_in *)sa)->sin_addr, addr, sizeof addr);
        else if (sa->sa_family == AF_INET6)
            inet_ntop(AF_INET6, &((const struct sockaddr_in6 *)sa)->sin6_addr, addr,
                      sizeof addr);
    }
    const char *end = toe == MHD_REQUEST_TERMINATED_COMPLETED_OK ? ""
                      : toe == MHD_REQUEST_TERMINATED_TIMEOUT_REACHED ? " (timed out)"
                      : toe == MHD_REQUEST_TERMINATED_CLIENT_ABORT ? " (client went away)"
                      : toe == MHD_REQUEST_TERMINATED_DAEMON_SHUTDOWN ? " (server stopped)"
                      : " (connection error)";
    char status[8], path[sizeof r->path + 16], who[sizeof r->who], client[sizeof addr];
    snprintf(status, sizeof status, "%u", r->status);
    log_path(path, sizeof path, r);
    log_field(who, sizeof who, r->who);
    log_field(client, sizeof client, addr);
    if (!r->quiet)      /* refusals under attack are counted instead (server.c) */
        tow_srv_log(s, "%s %s %s %s %s %.1f ms%s", client, r->method, path,
                    r->queued ? status : "-", who, 1000.0 * (tow_now_s() - r->started_s), end);
    if (r->pp)
        MHD_destroy_post_processor(r->pp);
    tow_strbuf_free(&r->file);
    tow_strbuf_free(&r->set);
    tow_strbuf_free(&r->opponent);
    memset(r->token, 0, sizeof r->token);
    free(r);
    *con_cls = NULL;
    atomic_fetch_sub(&s->in_flight, 1);
}
