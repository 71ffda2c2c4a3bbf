/* edit.c - `tow edit ENTRY.msl`: the live muscle editor on this machine
 * (tow_server.h).
 *
 * A small libmicrohttpd server, loopback only, in front of one file: the
 * page (server/pages/edit.html and the scripts of report/page/, embedded at
 * build time, so it works offline), /api/try (try.c: judge and play, never
 * store), /api/save (the edited text written back with a numbered backup,
 * or as another file beside it) and /api/osim (the OpenSim model of the
 * entry against the chosen opponent). No token: only this machine can
 * connect, and a request whose Host or Origin is not this server's own
 * address is refused, so neither another site open in the browser nor a
 * DNS name rebound to 127.0.0.1 can drive it. */
#include "server_internal.h"

#include "tow_report.h"
#include "page_assets.h"
#include "tow_study.h"

#include <errno.h>
#include <arpa/inet.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define EDIT_POST_BUFFER 8192

typedef struct {
    const tow_edit_options *opt;        /* as given */
    tow_rules rules;                    /* the rules every try is judged by */
    tow_opponents opponents;        /* the house muscle, then --against */
    char dir[4096];                     /* the entry's folder (save as writes there) */
    char base[256];                     /* the entry's file name */
    unsigned port;                      /* the port listened on */
    pthread_mutex_t save_lock;          /* one save at a time */
} edit_srv;

typedef struct {
    edit_srv *srv;                      /* the server */
    struct MHD_PostProcessor *pp;       /* the body's parser (owned), NULL without a body */
    tow_strbuf file, set, as, opponent; /* the fields */
    long body_bytes;                    /* body bytes so far */
    int too_big;                        /* 1: over max_body_bytes (413) */
} edit_req;

/* Every answer goes through the server's one responder (respond.c), so the
 * editor's headers and CSP are tow serve's. */
static enum MHD_Result answer(struct MHD_Connection *c, unsigned status, const char *kind,
                              const char *body, size_t len, const char *disposition)
{
    const char *headers[] = {"Content-Disposition", disposition, NULL};
    return tow_respond_with(c, NULL, status, kind, body, len, disposition ? headers : NULL);
}

static enum MHD_Result answer_error(struct MHD_Connection *c, unsigned status, const char *msg)
{
    char *text = tow_error_json(status, msg);
    enum MHD_Result rc = text ? answer(c, status, "json", text, strlen(text), NULL)
                              : MHD_NO;
    free(text);
    return rc;
}

static enum MHD_Result on_field(void *cls, enum MHD_ValueKind kind, const char *key,
                                const char *filename, const char *content_type,
                                const char *transfer_encoding, const char *data, uint64_t off,
                                size_t size)
{
    edit_req *r = cls;
    tow_strbuf *dst = !strcmp(key, "file") ? &r->file : !strcmp(key, "set") ? &r->set
                      : !strcmp(key, "as") ? &r->as : !strcmp(key, "opponent") ? &r->opponent
                      : NULL;
    if (dst && size > 0)
        tow_strbuf_add(dst, data, size);
    return MHD_YES;
}

/* Host (and Origin, when sent) must name this server: 127.0.0.1:PORT,
 * localhost:PORT or [::1]:PORT. */
static int own_address(const edit_srv *s, const char *h, int with_scheme)
{
    if (!h)
        return with_scheme;         /* no Origin: not a browser's cross-site request (no Host: refused) */
    const char *names[] = {"127.0.0.1", "localhost", "[::1]"};
    for (int i = 0; i < 3; i++) {
        char want[64];
        snprintf(want, sizeof want, "%s%s:%u", with_scheme ? "http://" : "", names[i], s->port);
        if (!strcmp(h, want))
            return 1;
    }
    return 0;
}

static enum MHD_Result serve_page(struct MHD_Connection *c, edit_srv *s)
{
    char *page = tow_editor_page(s->base, "edit");
    enum MHD_Result rc = page ? answer(c, 200, "editor", page, strlen(page), NULL)
                              : answer_error(c, 500, "the editor page is missing from this "
                                                     "build, or out of memory");
    free(page);
    return rc;
}

static enum MHD_Result serve_asset(struct MHD_Connection *c, const char *name)
{
    const char *kind;
    const tow_report_asset *a = tow_editor_asset(name, &kind);
    if (a)
        return answer(c, 200, kind, (const char *)a->data, a->size, NULL);
    return answer_error(c, 404, "no such file");
}

/* GET /api/start: the file as it is on disk, and whom it meets. */
static enum MHD_Result serve_start(struct MHD_Connection *c, edit_srv *s)
{
    char *text = NULL, err[300];
    long len = 0;
    if (tow_read_file(s->opt->entry_path, TOW_MSL_MAX_FILE_BYTES, &text, &len, err,
                      sizeof err) != 0) {
        char msg[512];
        snprintf(msg, sizeof msg, "%s: %s", s->opt->entry_path, err);
        return answer_error(c, 404, msg);
    }
    int n = s->opponents.count;
    const char **ids = malloc((size_t)(n > 0 ? n : 1) * sizeof *ids);
    for (int i = 0; ids && i < n; i++)
        ids[i] = s->opponents.list[i].id;
    char *out = ids ? tow_editor_start(s->base, text, -1, ids, n, 1) : NULL;
    free(ids);
    free(text);
    enum MHD_Result rc = out ? answer(c, 200, "json", out, strlen(out), NULL) : MHD_NO;
    free(out);
    return rc;
}

static enum MHD_Result serve_try(struct MHD_Connection *c, edit_srv *s, edit_req *r)
{
    tow_try_request q = {.rules = &s->rules, .opponents = s->opponents.list,
                         .opponent_count = s->opponents.count, .threads = s->opt->threads,
                         .name = s->base, .text = r->file.data ? r->file.data : "",
                         .len = r->file.len, .set = r->set.data, .set_len = r->set.len,
                         .opponent = r->opponent.data ? atoi(r->opponent.data) : 0};
    unsigned status;
    char err[1024];
    char *json = tow_try_answer(&q, &status, err, sizeof err);
    if (!json)
        return answer_error(c, status, err);
    enum MHD_Result rc = answer(c, 200, "json", json, strlen(json), NULL);
    free(json);
    return rc;
}

/* The text the edits make of the posted file, or NULL with *status and err. */
static char *edited_text(edit_srv *s, edit_req *r, unsigned *status, char *err, size_t size)
{
    const char *text = r->file.data ? r->file.data : "";
    if (!r->set.len)
        return strdup(text);
    tow_entry_edits ed;
    if (tow_entry_edits_from_json(r->set.data, r->set.len, &ed, err, size) != 0) {
        *status = 400;
        return NULL;
    }
    char *out = NULL;
    tow_diag_list d = {0};
    if (tow_entry_edit_text(s->base, text, (long)r->file.len, &ed, &out, &d) != 0) {
        *status = 422;
        snprintf(err, size, "%s", d.count && d.items[0].message ? d.items[0].message
                                                                : "the edits cannot be applied");
    }
    tow_diag_free(&d);
    tow_entry_edits_free(&ed);
    return out;
}

/* POST /api/save: the edited text to the entry's file (numbered backup), or
 * to "as", a file name in the same folder. */
static enum MHD_Result serve_save(struct MHD_Connection *c, edit_srv *s, edit_req *r)
{
    unsigned status = 200;
    char err[600];
    char path[8192];
    const char *as = r->as.data;
    if (as && *as) {
        size_t n = strlen(as);
        int ok = n >= 5 && n < 200 && !strchr(as, '/') && as[0] != '.' &&
                 !strcasecmp(as + n - 4, ".msl");
        for (size_t i = 0; ok && i < n; i++)
            ok = (unsigned char)as[i] >= 0x20 && as[i] != 0x7f;
        if (!ok)
            return answer_error(c, 400, "save as: give a file name ending in .msl, without "
                                        "'/' and not starting with '.' (it is written beside "
                                        "the entry)");
        snprintf(path, sizeof path, "%s/%s", s->dir, as);
    } else {
        snprintf(path, sizeof path, "%s", s->opt->entry_path);
    }
    char *text = edited_text(s, r, &status, err, sizeof err);
    if (!text)
        return answer_error(c, status, err);
    char backup[8300] = "";
    int unchanged = 0;
    tow_diag_list d = {0};
    pthread_mutex_lock(&s->save_lock);
    int rc = tow_write_file(path, text, strlen(text), TOW_REPLACE_BACKUP, backup, sizeof backup,
                            &unchanged, &d);
    pthread_mutex_unlock(&s->save_lock);
    if (rc != 0) {
        snprintf(err, sizeof err, "%s", d.count && d.items[0].message ? d.items[0].message
                                                                      : "the file could not "
                                                                        "be written");
        tow_diag_free(&d);
        free(text);
        return answer_error(c, 500, err);
    }
    tow_diag_free(&d);
    if (s->opt->log)
        tow_print_line(s->opt->log, "tow edit: saved %s%s%s%s", path,
                       unchanged ? " (unchanged)" : "", backup[0] ? ", previous kept as " : "",
                       backup);
    tow_json b = {0};
    json_t *o = tow_json_object(&b);
    tow_json_set(&b, o, "saved", tow_json_str(path));
    tow_json_set(&b, o, "backup", backup[0] ? tow_json_str(backup) : json_null());
    tow_json_set(&b, o, "unchanged", json_boolean(unchanged));
    tow_json_set(&b, o, "text", tow_json_text(text));
    free(text);
    char *out = tow_json_dump(&b, o, JSON_COMPACT);
    enum MHD_Result res = out ? answer(c, 200, "json", out, strlen(out), NULL)
                              : MHD_NO;
    free(out);
    return res;
}

/* POST /api/osim: the OpenSim model of the edited entry (left) against the
 * chosen opponent (right). */
static enum MHD_Result serve_osim(struct MHD_Connection *c, edit_srv *s, edit_req *r)
{
    unsigned status = 200;
    char err[600];
    char *text = edited_text(s, r, &status, err, sizeof err);
    if (!text)
        return answer_error(c, status, err);
    tow_entry e;
    tow_entry_options eo = {.rules = NULL};
    if (tow_entry_load_text(s->base, text, (long)strlen(text), NULL, NULL, &eo, &e) != 0 ||
        !e.built) {
        tow_entry_free(&e);
        free(text);
        return answer_error(c, 422, "this muscle does not build, so it has no OpenSim model; "
                                    "fix what the check says first");
    }
    int k = r->opponent.data ? atoi(r->opponent.data) : 0;
    if (k < 0 || k >= s->opponents.count)
        k = 0;
    char *xml = tow_osim_text(&e.model, s->opponents.list[k].muscle);
    tow_entry_free(&e);
    free(text);
    if (!xml)
        return answer_error(c, 500, "out of memory");
    enum MHD_Result rc = answer(c, 200, "xml", xml, strlen(xml),
                                "attachment; filename=\"tug_of_war.osim\"");
    free(xml);
    return rc;
}

static enum MHD_Result handle(void *cls, struct MHD_Connection *c, const char *url,
                              const char *method, const char *version, const char *upload_data,
                              size_t *upload_data_size, void **con_cls)
{
    edit_srv *s = cls;
    edit_req *r = *con_cls;
    if (!r) {
        if (!(r = calloc(1, sizeof *r)))
            return MHD_NO;
        r->srv = s;
        *con_cls = r;
        if (!own_address(s, MHD_lookup_connection_value(c, MHD_HEADER_KIND, "Host"), 0) ||
            !own_address(s, MHD_lookup_connection_value(c, MHD_HEADER_KIND, "Origin"), 1))
            return answer_error(c, 403, "this editor answers only its own page on this "
                                        "machine (Host or Origin is not its address)");
        if (!strcmp(method, "POST")) {
            r->pp = MHD_create_post_processor(c, EDIT_POST_BUFFER, on_field, r);
            if (!r->pp)
                return answer_error(c, 415, "send multipart/form-data with the field 'file'");
        }
        return MHD_YES;
    }
    if (*upload_data_size > 0) {
        r->body_bytes += (long)*upload_data_size;
        if (r->body_bytes > s->opt->max_body_bytes)
            r->too_big = 1;
        else if (r->pp)
            MHD_post_process(r->pp, upload_data, *upload_data_size);
        *upload_data_size = 0;
        return MHD_YES;
    }
    if (r->too_big)
        return answer_error(c, 413, "the request is too large for a muscle file");
    int get = !strcmp(method, "GET") || !strcmp(method, "HEAD");
    int post = !strcmp(method, "POST");
    if (get && (!strcmp(url, "/") || !strcmp(url, "/edit")))
        return serve_page(c, s);
    if (get && !strcmp(url, "/favicon.ico"))
        return answer(c, 204, "icon", "", 0, NULL);     /* none, and no 404 for it */
    if (get && !strncmp(url, "/assets/", 8))
        return serve_asset(c, url + 8);
    if (get && !strcmp(url, "/api/start"))
        return serve_start(c, s);
    if (post && !strcmp(url, "/api/try"))
        return serve_try(c, s, r);
    if (post && !strcmp(url, "/api/save"))
        return serve_save(c, s, r);
    if (post && !strcmp(url, "/api/osim"))
        return serve_osim(c, s, r);
    if (!strcmp(url, "/api/try") || !strcmp(url, "/api/save") || !strcmp(url, "/api/osim"))
        return answer_error(c, 405, "send it with POST");
    return answer_error(c, 404, "no such page (the editor is at /)");
}

static void completed(void *cls, struct MHD_Connection *c, void **con_cls,
                      enum MHD_RequestTerminationCode toe)
{
    edit_req *r = *con_cls;
    if (!r)
        return;
    if (r->pp)
        MHD_destroy_post_processor(r->pp);
    tow_strbuf_free(&r->file);
    tow_strbuf_free(&r->set);
    tow_strbuf_free(&r->as);
    tow_strbuf_free(&r->opponent);
    free(r);
    *con_cls = NULL;
}

void tow_edit_default_options(tow_edit_options *o)
{
    memset(o, 0, sizeof *o);
    o->port = 0;
    o->threads = 1;
    o->max_body_bytes = TOW_SERVER_DEFAULT_MAX_BODY;
    o->log = stderr;
    o->out = stdout;
}

int tow_edit_run(const tow_edit_options *o)
{
    edit_srv s;
    memset(&s, 0, sizeof s);
    s.opt = o;
    pthread_mutex_init(&s.save_lock, NULL);
    tow_diag_list diag = {0};
    int ok = 1;
    struct stat st;
    if (stat(o->entry_path, &st) != 0 || !S_ISREG(st.st_mode)) {
        tow_print_line(o->log, "tow edit: %s: %s (give the .msl file to edit; create one by "
                       "copying entries/feather.msl)", o->entry_path,
                       errno ? strerror(errno) : "not a regular file");
        ok = 0;
    }
    if (ok && tow_rules_load(o->rules_path, &s.rules, &diag) != 0)
        ok = 0;
    tow_opponents_options oo = {.house_path = o->house_path, .against = o->against,
                                .rules = &s.rules, .skip_path = o->entry_path};
    if (ok && tow_opponents_load(&oo, &s.opponents, &diag) != 0)
        ok = 0;
    tow_diag_print(&diag, o->log);
    tow_diag_free(&diag);
    if (!ok) {
        tow_opponents_free(&s.opponents);
        tow_rules_free(&s.rules);
        return 1;
    }
    const char *slash = strrchr(o->entry_path, '/');
    snprintf(s.base, sizeof s.base, "%s", slash ? slash + 1 : o->entry_path);
    if (slash)
        snprintf(s.dir, sizeof s.dir, "%.*s", (int)(slash - o->entry_path), o->entry_path);
    else
        snprintf(s.dir, sizeof s.dir, ".");
    sigset_t stop, old;
    tow_server_block_signals(&stop, &old);
    struct sockaddr_in addr;
    memset(&addr, 0, sizeof addr);
    addr.sin_family = AF_INET;
    addr.sin_port = htons((uint16_t)o->port);
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);      /* this machine only, always */
    struct MHD_Daemon *d = MHD_start_daemon(
        MHD_USE_THREAD_PER_CONNECTION | MHD_USE_INTERNAL_POLLING_THREAD | MHD_USE_POLL |
            MHD_USE_ITC,
        (uint16_t)o->port, NULL, NULL, handle, &s, MHD_OPTION_SOCK_ADDR, (struct sockaddr *)&addr,
        MHD_OPTION_CONNECTION_LIMIT, 64u, MHD_OPTION_CONNECTION_TIMEOUT, 30u,
        MHD_OPTION_NOTIFY_COMPLETED, completed, &s, MHD_OPTION_END);
    const union MHD_DaemonInfo *di = d ? MHD_get_daemon_info(d, MHD_DAEMON_INFO_BIND_PORT) : NULL;
    if (!d || !di) {
        tow_print_line(o->log, "tow edit: cannot listen on 127.0.0.1 port %d (in use? try "
                       "another --port, or --port 0 for any free one)", o->port);
        if (d)
            MHD_stop_daemon(d);
        pthread_sigmask(SIG_SETMASK, &old, NULL);
        tow_opponents_free(&s.opponents);
        tow_rules_free(&s.rules);
        return 1;
    }
    s.port = di->port;
    if (o->log)
        tow_print_line(o->log, "tow edit: %s against %d opponent%s (the house muscle first), "
                       "rules %s; Ctrl-C stops", o->entry_path, s.opponents.count,
                       s.opponents.count == 1 ? "" : "s", s.rules.path);
    if (o->out) {
        fprintf(o->out, "editor at http://127.0.0.1:%u/\n", s.port);
        fflush(o->out);
    }
    int sig = 0;
    while (sig != SIGTERM && sig != SIGINT)
        sig = sigwaitinfo(&stop, NULL);
    MHD_stop_daemon(d);
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    tow_opponents_free(&s.opponents);
    tow_rules_free(&s.rules);
    pthread_mutex_destroy(&s.save_lock);
    if (o->log)
        tow_print_line(o->log, "tow edit: stopped");
    return 0;
}
