/* server_internal.h - what the files of server/ share (tow_server.h has
 * the map). Not a public interface: the unit tests include it to test the
 * pieces (roster, rate, escaping, templates) without a socket. */
#ifndef TOW_SERVER_INTERNAL_H
#define TOW_SERVER_INTERNAL_H

#include <microhttpd.h>
#include <pthread.h>
#include <signal.h>
#include <sys/socket.h>
#include <stdatomic.h>
#include <stddef.h>

#include "tow_bracket.h"
#include "tow_entry.h"
#include "page_assets.h"
#include "tow_rules.h"
#include "tow_server.h"
#include "tow_util.h"

/* ---- Roster and tokens (roster.c) ---------------------------------------------- */

#define TOW_TOKEN_HASH_BYTES 32         /* SHA-256 of a token */

typedef struct {
    char name[TOW_STORE_NAME_MAX + 1];  /* roster name = submission name (NAME.msl) */
    unsigned char token_hash[TOW_TOKEN_HASH_BYTES]; /* SHA-256 of the token: the token
                                           itself is not kept, so no page or log can
                                           show it */
    double rate_tokens;                 /* uploads left in its rate bucket */
    double rate_updated_s;              /* monotonic time the bucket was last refilled, s */
    double view_tokens;                 /* views of the versions (/me, /api/me) left in
                                           their own bucket, at the upload rate */
    double view_updated_s;              /* monotonic time that bucket was last refilled, s */
    double try_tokens;                  /* /api/try requests left in its own bucket */
    double try_updated_s;               /* monotonic time that bucket was last refilled, s */
} tow_student;

typedef struct {
    int count;                          /* students */
    tow_student *students;              /* in roster order (owned) */
    int has_instructor;                 /* 1 when an instructor token was loaded */
    unsigned char instructor_hash[TOW_TOKEN_HASH_BYTES]; /* SHA-256 of the instructor's token */
} tow_roster;

#define TOW_WHO_NOBODY    (-1)          /* no token, or a token nobody holds */
#define TOW_WHO_INSTRUCTOR (-2)         /* the instructor's token */

/* Read a roster: NAME TOKEN a line, '#' comments, blank lines. Names are
 * submission names (tow_store_name_valid), tokens 1 to
 * TOW_TOKEN_MAX_CHARS characters of A-Z a-z 0-9 - _ . ~ (URL-safe). A
 * repeated name or token is an error, and so is a first column that looks
 * like a token (swapped columns); a token under 128 bits
 * (TOW_TOKEN_STRONG_CHARS) is an error, or a warning when allow_weak.
 * Messages name the line, never the token. 0, or -1 (diag). */
int tow_roster_load(const char *path, int allow_weak, tow_roster *out, tow_diag_list *diag);

/* The instructor's token: the first line of path that is not blank or a
 * comment, with the token rules above; refused when a student holds it.
 * 0, or -1 (diag). */
int tow_roster_load_instructor(tow_roster *r, const char *path, int allow_weak,
                               tow_diag_list *diag);

/* Who holds token (len bytes): a student index, TOW_WHO_INSTRUCTOR or
 * TOW_WHO_NOBODY. Hashes the token and compares the digest with every
 * holder's in constant time, visiting all of them whatever matches, so the
 * time taken says nothing about the token. */
int tow_roster_lookup(const tow_roster *r, const char *token, size_t len);

/* Equal in constant time for n bytes (no early exit). 1 or 0. */
int tow_ct_equal(const void *a, const void *b, size_t n);

/* Is this a token character (A-Z a-z 0-9 - _ . ~)? */
int tow_token_char(int c);

void tow_roster_free(tow_roster *r);

/* ---- Limits (limits.c) ------------------------------------------------------------- */

/* Monotonic seconds (CLOCK_MONOTONIC): for rates and timeouts, which a
 * change of the wall clock must not move. */
double tow_now_s(void);

/* A token bucket of per_minute uploads refilled at per_minute per minute:
 * take one. 1 when allowed; 0 when empty, with the seconds until the next
 * upload is allowed in *retry_s. The caller holds the lock that guards the
 * bucket. A fresh bucket (updated_s 0) is full. */
int tow_rate_take(double *tokens, double *updated_s, int per_minute, double now_s,
                  double *retry_s);

/* What the server knows of one client address (IPv4, or an IPv6 /64: one
 * host can hold a whole /64): its open connections and its failed logins. A fixed table (TOW_ADDR_SLOTS), open addressing; a
 * slot with no connection and no failure to remember is reused. */
#define TOW_ADDR_SLOTS 4096
#define TOW_ADDR_KEY 17                 /* family byte + 16 address bytes */

typedef struct {
    unsigned char key[TOW_ADDR_KEY];    /* the address (key[0]: 4 or 6; 0: never used; an
                                           IPv6 address by its first 64 bits) */
    int conns;                          /* connections open now */
    int fails;                          /* failed logins in a row (forgotten after
                                           TOW_LOGIN_FORGET_S without one) */
    double last_fail_s;                 /* monotonic time of the last failed login, s */
    double blocked_until_s;             /* no login is tried before this, s */
} tow_addr;

#define TOW_LOGIN_FREE_FAILS 5          /* failed logins before the first wait */
#define TOW_LOGIN_MAX_WAIT_S 60.0       /* the longest wait after a failed login */
#define TOW_LOGIN_FORGET_S 600.0        /* failures this old are forgotten */

/* The slot of address sa in table (TOW_ADDR_SLOTS), created when create;
 * NULL when sa is not IPv4/IPv6 or the table is full of live slots. The
 * caller holds the server's lock. */
tow_addr *tow_addr_find(tow_addr *table, const struct sockaddr *sa, double now_s, int create);

/* The wait after the fails-th failed login in a row: 0 for the first
 * TOW_LOGIN_FREE_FAILS, then 1 s doubling to TOW_LOGIN_MAX_WAIT_S. */
double tow_login_wait_s(int fails);

/* May a login be tried from a now? 1, or 0 with the wait in *retry_s. */
int tow_login_allowed(const tow_addr *a, double now_s, double *retry_s);

/* A failed login from a: counted, and the next one waits. */
void tow_login_failed(tow_addr *a, double now_s);

/* ---- Pages (pages.c, pages/ embedded as server_pages.c) ------------------------------- */

/* One embedded file of server/pages/ (generated at build time). */
typedef struct {
    const char *name;                   /* file name, e.g. "home.html" */
    const unsigned char *data;          /* its bytes */
    size_t size;                        /* their number */
} tow_page_file;

extern const tow_page_file tow_server_page_files[];  /* ends with {NULL, NULL, 0} */

/* The embedded file named name, or NULL. */
const tow_page_file *tow_page_find(const char *name);

/* Values are escaped by util's tow_html_escape (tow_util.h), the pages'
 * one escaper. */

/* A template's values: {{key}} is replaced by text HTML-escaped, {{{key}}}
 * by html as it is (a fragment this code built from escaped parts). */
typedef struct {
    const char *key;                    /* placeholder name */
    const char *text;                   /* value to escape, or NULL */
    const char *html;                   /* value inserted as it is (when text is NULL) */
} tow_page_value;

/* Render the embedded template name with values[0..n) into b. A
 * placeholder without a value, or an unknown template, is a bug: -1 (and
 * nothing is appended). 0 otherwise. */
int tow_page_render(tow_strbuf *b, const char *name, const tow_page_value *values, int n);

/* A whole page: layout.html around the body, with the title. Caller frees;
 * NULL on a bug or out of memory. */
char *tow_page_wrap(const char *title, const char *body_html);

/* ---- Verdicts of stored versions (student.c) ------------------------------------------- */

typedef struct {
    char sha256[TOW_SHA256_HEX_SIZE];   /* of the bytes judged */
    int valid;                          /* 1: legal under the server's rules */
    char broken[160];                   /* the broken rule ids, "volume, power" ("" if legal) */
    char muscle[TOW_NAME_MAX];          /* muscle name (untrusted: escape) */
    int has_pull;                       /* 1: pull_m was computed (legal entries) */
    double pull_m;                      /* qualifying pull against the house muscle at t = 1 s,
                                           m toward the entry's own side */
} tow_verdict;

#define TOW_VERDICT_CACHE 32768         /* verdicts kept (about 20 MB): the first page of
                                           versions (TOW_PAGE_VERSIONS, a key for each
                                           file and each content) of 300 students */

/* The verdict cache (cache.c): verdicts by key, the least recently used
 * going first when full. The caller holds the server's lock. */
typedef struct {
    char key[TOW_STORE_NAME_MAX + 120]; /* "s STUDENT SHA256" (bytes judged for a student)
                                           or "f STUDENT FILE BYTES MTIME INODE" (a stored
                                           file as it is now) */
    tow_verdict verdict;                /* what it was judged */
    int prev, next;                     /* the order of use, most recent first; -1 ends */
    int chain;                          /* the next slot of its hash bucket, -1 ends */
} tow_vcache_slot;

typedef struct {
    tow_vcache_slot *slots;             /* capacity slots (owned) */
    int *buckets;                       /* capacity hash buckets: first slot, or -1 (owned) */
    int capacity;                       /* slots */
    int used;                           /* slots holding a verdict */
    int head, tail;                     /* most and least recently used slot, -1 when empty */
    long hits, misses, evictions;       /* counts since init (tests, the log) */
} tow_vcache;

/* An empty cache of capacity verdicts. 0, or -1 out of memory. */
int tow_vcache_init(tow_vcache *c, int capacity);
void tow_vcache_free(tow_vcache *c);

/* The verdict under key into *out, made the most recently used: 1; 0 when
 * there is none, or when want_pull and a legal verdict has no pull yet. */
int tow_vcache_get(tow_vcache *c, const char *key, int want_pull, tow_verdict *out);

/* Keep v under key (replacing what it held); when full the least recently
 * used verdict goes. */
void tow_vcache_put(tow_vcache *c, const char *key, const tow_verdict *v);

/* The key of bytes with this SHA-256 judged for student (a roster index):
 * another student's key differs, so no answer is faster because of what
 * someone else sent. 0, or -1 when size is too small. */
int tow_vcache_key_bytes(char *buf, size_t size, int student, const char *sha256);

/* The key of a stored file of student as the listing saw it (name, size,
 * modification time, inode): the store replaces a file by renaming a new
 * one over it, so new bytes always come with a new key. 0, or -1. */
int tow_vcache_key_file(char *buf, size_t size, int student, const tow_store_version *v);

/* One stored version of a student's entry. */
typedef struct {
    tow_store_version store;            /* what the store says of it (number, file, when) */
    tow_verdict verdict;                /* its verdict now */
} tow_version;

/* ---- The server ---------------------------------------------------------------------- */

/* One connection, known to the reaper (server.c). */
typedef struct tow_conn {
    int fd;                             /* its socket */
    double request_started_s;           /* monotonic time the current request began to
                                           arrive (connection start, or the end of the
                                           previous response), s */
    int receiving;                      /* 1 until the current request has arrived whole */
    int reaped;                         /* 1 once the reaper has cut it off */
    int headers_in;                     /* 1 once the current request's headers arrived */
    int over_cap;                       /* 1: opened beyond the per-address limit (503) */
    tow_addr *addr;                     /* its client address's slot, or NULL */
    struct tow_conn *prev, *next;       /* the server's list */
} tow_conn;

typedef struct {
    const tow_server_options *opt;      /* as given */
    tow_roster roster;                  /* who is who */
    tow_rules rules;                    /* the rules every upload is judged by */
    int have_house;                     /* 1 once house_model is loaded */
    char house_path[4096];              /* the house muscle's file (also the tournament's) */
    tow_muscle house_model;             /* the house muscle (qualifying pulls) */
    tow_bracket_entry house;            /* it, as the reference entry */
    char deadline_text[32];             /* the deadline as ISO-8601 UTC ("" if none) */
    struct MHD_Daemon *daemon;          /* the HTTP server */
    atomic_int stopping;                /* 1 after SIGTERM/SIGINT: new requests get 503 */
    atomic_int in_flight;               /* requests begun and not yet completed */
    pthread_mutex_t lock;               /* guards rate buckets, the verdict cache and
                                           the connection list */
    tow_vcache cache;                   /* verdicts by student and SHA-256 or stored file
                                           (TOW_VERDICT_CACHE, owned; the lock) */
    pthread_mutex_t tournament_lock;    /* one tournament run at a time */
    pthread_mutex_t log_lock;           /* keeps a group of diagnostic lines together (each
                                           single line is one stdio call anyway) */
    tow_conn *conns;                    /* open connections (the reaper's list) */
    tow_addr *addrs;                    /* client addresses, TOW_ADDR_SLOTS (owned; the lock) */
    /* Refusals, counted and said on the log once a second (not a line each). */
    atomic_long refused_mhd;            /* connections MHD closed at once (a limit) */
    atomic_long refused_503;            /* connections answered 503 over the per-address limit */
    atomic_long refused_429;            /* logins refused while an address waits */
    atomic_long mhd_lines;              /* libmicrohttpd messages written this second */
    atomic_long mhd_unsaid;             /* and not written (over MHD_LINES_PER_S) */
    long cut_headers;                   /* requests cut off: headers too slow (the lock) */
    long cut_request;                   /* requests cut off: whole request too slow (the lock) */
    double refusals_logged_s;           /* when they were last said */
    char *tls_cert;                     /* PEM text of --tls-cert, NULL without TLS (owned) */
    char *tls_key;                      /* PEM text of --tls-key (owned, wiped when freed) */
    long tls_key_len;                   /* its length */
} tow_srv;

/* A log line "tow serve: ..." (with the time), whole. Never give it a token. */
void tow_srv_log(tow_srv *s, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* The verdict of bytes already read for student (a roster index; cached
 * by student and SHA-256; the pull computed for legal entries when
 * want_pull). Fills *v; 0, or -1 out of memory. */
int tow_srv_verdict(tow_srv *s, int student, const char *name, const char *text, long len,
                    int want_pull, tow_verdict *v);

/* The verdict of an entry already judged for student (e.g. an upload),
 * cached like the above; the pull computed when want_pull and the entry is
 * legal. */
void tow_srv_verdict_of(tow_srv *s, int student, const tow_entry *e, int want_pull,
                        tow_verdict *v);

/* The qualifying pull of a built muscle against the house muscle, m. */
double tow_srv_pull(tow_srv *s, const tow_muscle *m, const char *id);

/* A page of a student's stored versions, current first, then kept ones
 * newest first: the limit versions from offset on (limit <= 0: all). Only
 * those are judged, each looked up first by its file as it is now (name,
 * size, time, inode) in the verdict cache, so a page costs the same
 * however many versions there are. *out allocated (free it); *total the
 * number of versions; returns the count on this page, or -1 (folder
 * unreadable, memory). want_pull: compute the pull of every legal version.
 * *current (may be NULL) is the current entry, judged, whichever page this
 * is, from the same read of the folder (store.number -1: none stored). */
int tow_srv_versions(tow_srv *s, int student, int offset, int limit, int want_pull,
                     tow_version **out, int *total, tow_version *current);

#define TOW_PAGE_VERSIONS 50            /* versions on /me and /api/me unless asked */
#define TOW_PAGE_VERSIONS_MAX 500       /* the most /api/me?limit= gives at once */

/* ---- Requests (routes.c and the handlers) ----------------------------------------------- */

typedef enum {
    TOW_ROUTE_HOME = 0,                 /* GET / */
    TOW_ROUTE_SUBMIT,                   /* POST /submit (HTML) and /api/submit (JSON) */
    TOW_ROUTE_STUDENT,                  /* /me (HTML), /api/me (JSON) */
    TOW_ROUTE_CLASS,                    /* /instructor (HTML), /api/class (JSON) */
    TOW_ROUTE_TOURNAMENT,               /* POST /instructor/tournament, /api/tournament */
    TOW_ROUTE_RESULTS,                  /* GET /results/... (the published page) */
    TOW_ROUTE_EDIT,                     /* GET /edit: the live editor's page (try.c) */
    TOW_ROUTE_EDIT_ASSET,               /* GET /assets/NAME: its scripts and style */
    TOW_ROUTE_TRY,                      /* POST /api/try: judge and play, never store */
    TOW_ROUTE_TRY_START,                /* GET /api/start: the student's current entry */
    TOW_ROUTE_NOT_FOUND                 /* anything else */
} tow_route;

#define TOW_FIELD_TOKEN_MAX (TOW_TOKEN_MAX_CHARS + 1) /* longest token field kept, bytes */

/* One request's state across the handler's calls. */
typedef struct {
    tow_srv *srv;                       /* the server */
    tow_route route;                    /* what was asked for */
    int api;                            /* 1: answer JSON (/api/...), 0: HTML */
    int post;                           /* 1: method POST */
    struct MHD_PostProcessor *pp;       /* MHD's body parser, NULL without a body (owned) */
    tow_strbuf file;                    /* the field `file`: the uploaded bytes */
    int has_file;                       /* 1 once a field `file` was seen */
    int file_parts;                     /* `file` parts seen (more than 1: refused, 400) */
    size_t file_end;                    /* where the last piece of `file` ended in its part */
    char token[TOW_FIELD_TOKEN_MAX + 1];/* the field `token`, or the Bearer token */
    size_t token_len;                   /* its length */
    int token_bad;                      /* 1: a token longer than any roster token was sent */
    int bearer;                         /* 1: the token came in an Authorization header */
    tow_strbuf set;                     /* the field `set` of /api/try (the editor's values) */
    tow_strbuf opponent;                /* the field `opponent` of /api/try */
    long body_bytes;                    /* body bytes received so far */
    int too_big;                        /* 1: the body went over the limit (413) */
    int malformed;                      /* 1: MHD's post processor could not parse it (400) */
    int queued;                         /* 1 once a response was queued */
    unsigned status;                    /* the status answered (for the log) */
    char who[TOW_STORE_NAME_MAX + 16];  /* who it was, for the log ("-" before auth) */
    char path[160];                     /* the URL path of a route we serve, cut, for the
                                           log (cleaned when logged; "" for no route) */
    char method[24];                    /* the method, for the log (an HTTP one, or
                                           "(other method)") */
    int quiet;                          /* 1: counted with the refusals, no log line */
    double started_s;                   /* monotonic time it began, s */
    tow_conn *conn;                     /* its connection's reaper record, or NULL */
} tow_request;

/* Queue an answer (respond.c). The body is copied. kind chooses the
 * content type and security headers: "html", "json", "text", "xml",
 * "icon", and for the live editor "editor" (HTML), "js" and "css", whose
 * policy lets the page run its own scripts (and nothing else). Records the
 * status in r (r may be NULL: `tow edit`, which has no requests of this
 * server's kind). MHD_YES or MHD_NO. */
enum MHD_Result tow_respond(struct MHD_Connection *c, tow_request *r, unsigned status,
                            const char *kind, const char *body, size_t len);

/* The JSON body of an error, {"error": message, "status": N} (message
 * cleaned: jansson takes only valid UTF-8), for the portal and tow edit's
 * server alike; NULL when out of memory (free it). */
char *tow_error_json(unsigned status, const char *message);

/* An error as JSON (tow_error_json) or as an HTML page, per r->api.
 * message is plain text (escaped for HTML). */
enum MHD_Result tow_respond_error(struct MHD_Connection *c, tow_request *r, unsigned status,
                                  const char *message);

/* The same with extra headers (name/value pairs, NULL-terminated). */
enum MHD_Result tow_respond_error_with(struct MHD_Connection *c, tow_request *r,
                                       unsigned status, const char *message,
                                       const char *const *headers);

/* tow_respond with extra headers: name/value pairs, NULL-terminated. */
enum MHD_Result tow_respond_with(struct MHD_Connection *c, tow_request *r, unsigned status,
                                 const char *kind, const char *body, size_t len,
                                 const char *const *headers);

/* The handlers, called once the request has arrived whole and its token
 * (if any) is known. who: a student index or TOW_WHO_INSTRUCTOR; the
 * routes check who may ask before calling. */
enum MHD_Result tow_handle_home(struct MHD_Connection *c, tow_request *r);
enum MHD_Result tow_handle_submit(struct MHD_Connection *c, tow_request *r, int student);
enum MHD_Result tow_handle_student(struct MHD_Connection *c, tow_request *r, int student);
enum MHD_Result tow_handle_class(struct MHD_Connection *c, tow_request *r);
enum MHD_Result tow_handle_tournament(struct MHD_Connection *c, tow_request *r);
enum MHD_Result tow_handle_results(struct MHD_Connection *c, tow_request *r, const char *url);
/* The live editor in `tow serve` (try.c): its page and assets (no token:
 * the page asks for it), /api/start and /api/try for a student. */
/* The live editor's script or style sheet called name (try.c), with its
 * respond kind ("js" or "css"); NULL for any other name. */
const tow_report_asset *tow_editor_asset(const char *name, const char **kind);

/* The editor's page (server/pages/edit.html) for the file shown as file,
 * in mode "edit" (tow edit) or "serve"; NULL when the page is missing from
 * the build or out of memory. Caller frees. (try.c) */
char *tow_editor_page(const char *file, const char *mode);

/* GET /api/start's answer: the file's name as shown and its text, whether
 * it is the student's current entry (current < 0: not said), the opponents'
 * ids and whether the page may save. JSON; caller frees; NULL when out of
 * memory. (try.c) */
char *tow_editor_start(const char *file, const char *text, int current,
                       const char *const *opponents, int opponent_count, int can_save);

/* Block SIGTERM and SIGINT in every thread (server.c; taken by the caller's
 * sigtimedwait on stop) and ignore SIGPIPE; old: the mask to restore. */
void tow_server_block_signals(sigset_t *stop, sigset_t *old);

enum MHD_Result tow_handle_edit_page(struct MHD_Connection *c, tow_request *r, const char *url);
enum MHD_Result tow_handle_try(struct MHD_Connection *c, tow_request *r, int student);
enum MHD_Result tow_handle_try_start(struct MHD_Connection *c, tow_request *r, int student);

/* The student page's body (versions table and pull), for /me and after an
 * upload. Appends to b; 0 or -1. */
int tow_student_fragment(tow_srv *s, int student, tow_strbuf *b);

/* The request handler and its companions for MHD (routes.c). */
enum MHD_Result tow_route_request(void *cls, struct MHD_Connection *c, const char *url,
                                  const char *method, const char *version,
                                  const char *upload_data, size_t *upload_data_size,
                                  void **con_cls);
void tow_route_completed(void *cls, struct MHD_Connection *c, void **con_cls,
                         enum MHD_RequestTerminationCode toe);

/* ---- The live editor's answer (try.c; `tow edit` in edit.c, /api/try) ---------------- */

/* One /api/try request, its fields read. */
typedef struct {
    const tow_rules *rules;             /* judge by these */
    const tow_bracket_entry *opponents; /* whom to play, the house muscle first */
    int opponent_count;                 /* their number */
    int threads;                        /* worker threads for the batch */
    const char *name;                   /* the entry's name in messages */
    const char *text;                   /* the field `file`: the entry's bytes */
    size_t len;                         /* their number */
    const char *set;                    /* the field `set`: design variables as JSON, or NULL */
    size_t set_len;                     /* its bytes */
    int opponent;                       /* the field `opponent`: whose match comes first */
} tow_try_request;

/* The answer's JSON (tow_try_json; caller frees) with *status 200, or NULL
 * with *status (400: `set` is not valid; 500: memory) and the message in
 * err. An edit the text cannot take (it does not read) is no error: the
 * text is judged as it is, and tow check's messages say why. */
char *tow_try_answer(const tow_try_request *q, unsigned *status, char *err, size_t err_size);

#endif
