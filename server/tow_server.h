/* tow_server.h - `tow serve`: the class's submission server.
 *
 * An HTTP server on libmicrohttpd (no HTTP parsing of ours: requests,
 * headers and multipart bodies are MHD's) in front of the entry pipeline
 * and the submission store. A student uploads with the token the roster
 * gives them; the upload is judged exactly as `tow check` judges a file
 * and, when legal, stored exactly as `tow submit --as NAME` stores it
 * (entry/: tow_entry_load_text, tow_store_submission). The instructor sees
 * the class and publishes the tournament page (report/publish.c).
 *
 * The parts, one concern a file:
 *   server.c    start, the listening line, signals, graceful stop, the
 *               reaper of requests that take too long
 *   routes.c    the request handler: routes, the body (MHD's post
 *               processor), early refusals (413, 401, 403), the access log
 *   roster.c    roster and instructor token, tokens made from getrandom,
 *               looked up in constant time
 *   limits.c    per-token upload rate (and views of the versions), the deadline
 *   submit.c    one upload: judge, store, qualifying pull, the answer
 *   student.c   a student's versions, a page at a time, and their verdicts
 *   cache.c     the verdict cache: per student, least recently used out first
 *   class.c     the instructor's view of the class and its duplicates
 *   publish.c   running the tournament and serving its page read-only
 *   pages.c     HTML pages from templates (server/pages/, embedded at build
 *               time), every value HTML-escaped
 *   respond.c   responses with their security headers
 *
 * Exit status of tow_server_run: 0 after SIGTERM or SIGINT once the
 * requests in flight are answered, 1 when the server cannot start (each
 * reason said on the log, with what to do). */
#ifndef TOW_SERVER_H
#define TOW_SERVER_H

#include <stdio.h>
#include <time.h>

/* Defaults (the README's "limits" and `tow serve --help`). */
#define TOW_SERVER_DEFAULT_PORT         8080
#define TOW_SERVER_DEFAULT_BIND         "127.0.0.1"   /* loopback only unless told */
#define TOW_SERVER_DEFAULT_MAX_BODY     (256L * 1024) /* request body limit, bytes */
#define TOW_SERVER_DEFAULT_CONNECTIONS  256           /* open connections at once */
#define TOW_SERVER_DEFAULT_RATE         10            /* uploads per token per minute */
#define TOW_SERVER_DEFAULT_MAX_VERSIONS 200           /* versions kept per student (quota) */
#define TOW_SERVER_TRY_RATE             600           /* /api/try per student per minute (the
                                                         editor sends at most 20 a second
                                                         while a slider moves) */
#define TOW_SERVER_DEFAULT_IDLE_S       10            /* a silent connection is closed */
#define TOW_SERVER_DEFAULT_REQUEST_S    60            /* a request must arrive within this */
#define TOW_SERVER_DEFAULT_HEADER_S     10            /* a request's headers must arrive within this */
#define TOW_SERVER_DEFAULT_PER_IP       32            /* connections at once from one address */
#define TOW_SERVER_PER_IP_SPARE         4             /* beyond the per-address limit, this many
                                                         more are answered 503 (the next are
                                                         closed at once by MHD) */
#define TOW_SERVER_RETRY_AFTER_S        5             /* Retry-After of an over-limit 503 */

/* Tokens: 18 random bytes (144 bits) from getrandom, as 24 base64url
 * characters (A-Z a-z 0-9 - _: safe in URLs, headers and files). */
#define TOW_TOKEN_BYTES 18
#define TOW_TOKEN_CHARS 24
#define TOW_TOKEN_STRONG_CHARS 22       /* 128 bits in base64url: a roster token shorter than
                                           this is refused (it can be guessed), unless the
                                           server is told --allow-weak-tokens */
#define TOW_TOKEN_MAX_CHARS 256         /* longest token a roster may hold */

typedef struct {
    const char *submissions_dir;        /* where entries are stored (must exist) */
    const char *roster_path;            /* roster file: NAME TOKEN lines */
    const char *instructor_token_path;  /* file holding the instructor's token; NULL: no
                                           instructor page */
    const char *publish_dir;            /* where the tournament page is written and served
                                           from (created one level deep when run) */
    const char *rules_path;             /* rules file; NULL: the shipped constraints/rules.txt */
    const char *house_path;             /* house muscle; NULL: the shipped constraints/house.msl */
    const char *bind_addr;              /* numeric address to listen on (IPv4 or IPv6) */
    int port;                           /* TCP port; 0: any free port (printed) */
    int has_deadline;                   /* 1: uploads refused (403) after deadline */
    time_t deadline;                    /* the deadline, seconds since the epoch (UTC) */
    long max_body_bytes;                /* request body limit (413 above), bytes */
    int max_connections;                /* open connections at once (more are closed at once) */
    int rate_per_minute;                /* uploads per token per minute, also the burst size;
                                           views of the versions (/me) have their own bucket
                                           at this rate */
    int max_versions;                   /* versions kept per student in submissions_dir;
                                           older ones are moved to its archive/ (0: no
                                           limit, else >= 2) */
    int idle_timeout_s;                 /* a connection silent this long is closed, s */
    int request_timeout_s;              /* a request still arriving after this is cut off, s */
    int header_timeout_s;               /* a request whose headers are not all in after this is
                                           cut off, s (slowloris) */
    int per_ip;                         /* connections at once from one client address */
    int allow_weak_tokens;              /* 1: roster and instructor tokens under 128 bits are
                                           accepted (with a warning) instead of refused */
    const char *tls_cert_path;          /* PEM certificate (chain); with tls_key_path: HTTPS */
    const char *tls_key_path;           /* PEM private key of tls_cert_path */
    int threads;                        /* matches in parallel for the tournament (>= 1) */
    FILE *log;                          /* the access and event log (never a token) */
    FILE *out;                          /* where "listening on ..." goes (flushed) */
} tow_server_options;

/* Fill o with the defaults above (stderr log, stdout for the address). */
void tow_server_default_options(tow_server_options *o);

/* Load roster, rules and house muscle, listen, print "listening on
 * http://ADDR:PORT/" on o->out, serve until SIGTERM or SIGINT, then stop
 * accepting, answer the requests in flight and return 0. 1 when it cannot
 * start. Blocks SIGTERM and SIGINT in the calling thread (and so in every
 * thread the server starts) to receive them itself. */
int tow_server_run(const tow_server_options *o);

/* A fresh token: TOW_TOKEN_BYTES from getrandom as TOW_TOKEN_CHARS
 * base64url characters and a NUL. 0, or -1 when the system gives no
 * randomness (never a weaker fallback). */
int tow_token_generate(char out[TOW_TOKEN_CHARS + 1]);

/* Why tow_token_file_create failed (errno says more). */
typedef enum {
    TOW_TOKEN_FILE_OK = 0,
    TOW_TOKEN_FILE_NO_RANDOM,   /* the system gives no randomness (getrandom) */
    TOW_TOKEN_FILE_OPEN,        /* path cannot be created; EEXIST: it exists already */
    TOW_TOKEN_FILE_WRITE        /* writing or syncing it failed (the file is removed) */
} tow_token_file_status;

/* A fresh instructor token (tow_token_generate) written as the one line of a
 * new file path, mode 600: created exclusively (an existing token is never
 * replaced), symlinks not followed, synced; the token is wiped from memory.
 * The file tow_serve reads with --instructor-token-file. TOW_TOKEN_FILE_OK,
 * or why not with errno set. */
tow_token_file_status tow_token_file_create(const char *path);

/* Parse an ISO-8601 date and time: YYYY-MM-DDTHH:MM[:SS] (or a space for
 * T) followed by Z, +HH:MM, -HH:MM, +HHMM or nothing (local time). 0, or
 * -1 with what to write instead in err. */
int tow_deadline_parse(const char *text, time_t *out, char *err, size_t err_size);

/* t as ISO-8601 UTC, "2025-05-01T15:00:00Z" (buf of at least 21 bytes). */
void tow_deadline_format(time_t t, char *buf, size_t size);

/* ---- `tow edit ENTRY.msl`: the live editor on this machine (edit.c) ---- */

typedef struct {
    const char *entry_path;             /* the .msl file edited (saved back with a backup) */
    const char *against;                /* opponents after the house muscle: a folder of
                                           entries or one file; NULL: the house muscle alone */
    const char *rules_path;             /* rules file; NULL: the shipped constraints/rules.txt */
    const char *house_path;             /* house muscle; NULL: the shipped constraints/house.msl */
    int port;                           /* TCP port on 127.0.0.1; 0: any free port (printed) */
    int threads;                        /* matches in parallel per try (>= 1) */
    long max_body_bytes;                /* request body limit, bytes */
    FILE *log;                          /* messages (stderr) */
    FILE *out;                          /* where "editor at URL" goes (stdout, flushed) */
} tow_edit_options;

/* The defaults: any free port, one thread, the server's body limit. */
void tow_edit_default_options(tow_edit_options *o);

/* Load rules, house muscle and opponents, listen on 127.0.0.1 (only), print
 * "editor at http://127.0.0.1:PORT/" on o->out and serve until SIGTERM or
 * SIGINT: 0. 1 when it cannot start (said on o->log). */
int tow_edit_run(const tow_edit_options *o);

#endif
