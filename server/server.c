/* server.c - start, serve, stop (tow_server.h).
 *
 * MHD runs a thread per connection (MHD_USE_THREAD_PER_CONNECTION): judging
 * an entry and its qualifying pull take a few milliseconds of CPU, and in a
 * thread of its own one request never delays another's. The main thread
 * waits for SIGTERM or SIGINT (blocked everywhere, taken with sigtimedwait)
 * and, between signals, reaps requests that take too long to arrive: MHD's
 * idle timeout closes a silent connection, but a client dribbling a byte a
 * second would otherwise hold its connection for ever.
 *
 * Stopping: the listening socket is closed at once (MHD_quiesce_daemon),
 * the requests in flight are answered (with "Connection: close"), then MHD
 * stops. The store is atomic, so whatever happens nothing is half-written. */
#include "server_internal.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <signal.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#define REAP_INTERVAL_S 0.25        /* how often the reaper looks */
#define MHD_LINES_PER_S 5           /* libmicrohttpd's messages said a second, at most */

void tow_server_default_options(tow_server_options *o)
{
    memset(o, 0, sizeof *o);
    o->bind_addr = TOW_SERVER_DEFAULT_BIND;
    o->port = TOW_SERVER_DEFAULT_PORT;
    o->publish_dir = "results";
    o->max_body_bytes = TOW_SERVER_DEFAULT_MAX_BODY;
    o->max_connections = TOW_SERVER_DEFAULT_CONNECTIONS;
    o->rate_per_minute = TOW_SERVER_DEFAULT_RATE;
    o->max_versions = TOW_SERVER_DEFAULT_MAX_VERSIONS;
    o->idle_timeout_s = TOW_SERVER_DEFAULT_IDLE_S;
    o->request_timeout_s = TOW_SERVER_DEFAULT_REQUEST_S;
    o->header_timeout_s = TOW_SERVER_DEFAULT_HEADER_S;
    o->per_ip = TOW_SERVER_DEFAULT_PER_IP;
    o->threads = 1;
    o->log = stderr;
    o->out = stdout;
}

/* ---- The log ---- */

void tow_srv_log(tow_srv *s, const char *fmt, ...)
{
    FILE *log = s->opt->log;
    if (!log)
        return;
    char when[32], line[2048];
    tow_deadline_format(time(NULL), when, sizeof when);
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    /* One call per line: stdio locks the stream for it, so lines of
     * different threads (and of a tournament run) never mix. Names and
     * paths in it are the students': cleaned. */
    tow_print_line(log, "tow serve: %s %s", when, line);
    fflush(log);
}

/* MHD's own messages (a failed bind, a connection limit reached). A
 * refused connection is only counted: an attacker reopening connections
 * would otherwise write a line each (the reaper says the count once a
 * second). The rest go through the one cleaner, like every logged field. */
static void mhd_log(void *cls, const char *fmt, va_list ap)
{
    tow_srv *s = cls;
    char msg[512];
    vsnprintf(msg, sizeof msg, fmt, ap);
    if (strstr(msg, "connection limit") || strstr(msg, "Connection limit")) {
        atomic_fetch_add(&s->refused_mhd, 1);
        return;
    }
    /* Any other message may be one a client can cause at will (closing a
     * connection mid-request): a few lines a second, the rest counted. */
    if (atomic_fetch_add(&s->mhd_lines, 1) >= MHD_LINES_PER_S) {
        atomic_fetch_add(&s->mhd_unsaid, 1);
        return;
    }
    size_t n = strlen(msg);
    while (n > 0 && (msg[n - 1] == '\n' || msg[n - 1] == '\r'))
        msg[--n] = '\0';
    char *clean = tow_utf8_clean(msg);
    tow_srv_log(s, "libmicrohttpd: %s", clean ? clean : "?");
    free(clean);
}

static void print_diag(tow_srv *s, const tow_diag_list *diag)
{
    if (!s->opt->log)
        return;
    pthread_mutex_lock(&s->log_lock);
    tow_diag_print(diag, s->opt->log);
    fflush(s->opt->log);
    pthread_mutex_unlock(&s->log_lock);
}

/* ---- Connections and the reaper ---- */

static void on_connection(void *cls, struct MHD_Connection *c, void **socket_context,
                          enum MHD_ConnectionNotificationCode code)
{
    tow_srv *s = cls;
    if (code == MHD_CONNECTION_NOTIFY_STARTED) {
        const union MHD_ConnectionInfo *ci =
            MHD_get_connection_info(c, MHD_CONNECTION_INFO_CONNECTION_FD);
        tow_conn *k = calloc(1, sizeof *k);
        if (!k || !ci) {
            free(k);            /* unreaped, still bounded by MHD's idle timeout */
            *socket_context = NULL;
            return;
        }
        k->fd = ci->connect_fd;
        k->request_started_s = tow_now_s();
        k->receiving = 1;
        const union MHD_ConnectionInfo *ai =
            MHD_get_connection_info(c, MHD_CONNECTION_INFO_CLIENT_ADDRESS);
        pthread_mutex_lock(&s->lock);
        /* Its address's share: past --per-ip it is answered 503 (routes.c);
         * MHD itself closes the ones past the spare at once. */
        k->addr = tow_addr_find(s->addrs, ai ? ai->client_addr : NULL, k->request_started_s, 1);
        if (k->addr && ++k->addr->conns > s->opt->per_ip)
            k->over_cap = 1;
        k->next = s->conns;
        if (s->conns)
            s->conns->prev = k;
        s->conns = k;
        pthread_mutex_unlock(&s->lock);
        *socket_context = k;
    } else if (code == MHD_CONNECTION_NOTIFY_CLOSED && *socket_context) {
        /* Called before MHD closes the socket, so the reaper (which holds
         * the same lock) never shuts down a descriptor reused by another. */
        tow_conn *k = *socket_context;
        pthread_mutex_lock(&s->lock);
        if (k->addr)
            k->addr->conns--;
        if (k->prev)
            k->prev->next = k->next;
        else
            s->conns = k->next;
        if (k->next)
            k->next->prev = k->prev;
        pthread_mutex_unlock(&s->lock);
        free(k);
        *socket_context = NULL;
    }
}

/* Cut off every request whose headers are not all in after the header
 * timeout (slowloris: a header byte every few seconds is never idle), or
 * that is still arriving after the request timeout: shutting the socket
 * down wakes its thread, which sees the end and closes it. */
static void reap(tow_srv *s)
{
    double now = tow_now_s();
    pthread_mutex_lock(&s->lock);
    for (tow_conn *k = s->conns; k; k = k->next) {
        if (!k->receiving || k->reaped)
            continue;
        double age = now - k->request_started_s;
        int slow_headers = !k->headers_in && age > s->opt->header_timeout_s;
        if (slow_headers || age > s->opt->request_timeout_s) {
            shutdown(k->fd, SHUT_RDWR);
            k->reaped = 1;
            if (slow_headers)
                s->cut_headers++;
            else
                s->cut_request++;
        }
    }
    pthread_mutex_unlock(&s->lock);
}

/* What was refused or cut off since the last time, one line at most once a
 * second (an attack must not fill the disk with a line a connection). */
static void log_refusals(tow_srv *s, int now_anyway)
{
    double now = tow_now_s();
    if (!now_anyway && now - s->refusals_logged_s < 1.0)
        return;
    s->refusals_logged_s = now;
    long mhd = atomic_exchange(&s->refused_mhd, 0);
    long busy = atomic_exchange(&s->refused_503, 0);
    long logins = atomic_exchange(&s->refused_429, 0);
    atomic_store(&s->mhd_lines, 0);
    long unsaid = atomic_exchange(&s->mhd_unsaid, 0);
    pthread_mutex_lock(&s->lock);
    long headers = s->cut_headers, whole = s->cut_request;
    s->cut_headers = s->cut_request = 0;
    pthread_mutex_unlock(&s->lock);
    if (mhd + busy + logins + headers + whole + unsaid == 0)
        return;
    char line[600] = "";
    size_t n = 0;
#define SAY(cond, ...) \
    if (cond && n < sizeof line) \
        n += (size_t)snprintf(line + n, sizeof line - n, __VA_ARGS__)
    SAY(mhd, "; %ld connection%s closed at once (over %d from one address, or %d in all)", mhd,
        mhd == 1 ? "" : "s", s->opt->per_ip + TOW_SERVER_PER_IP_SPARE, s->opt->max_connections);
    SAY(busy, "; %ld answered 503 (over %d connections from one address)", busy,
        s->opt->per_ip);
    SAY(logins, "; %ld login%s answered 429 (an address waiting after failed logins)", logins,
        logins == 1 ? "" : "s");
    SAY(headers, "; %ld request%s cut off (headers not in after %d s)", headers,
        headers == 1 ? "" : "s", s->opt->header_timeout_s);
    SAY(whole, "; %ld request%s cut off (still arriving after %d s)", whole,
        whole == 1 ? "" : "s", s->opt->request_timeout_s);
    SAY(unsaid, "; %ld more libmicrohttpd message%s not written (like the ones above)", unsaid,
        unsaid == 1 ? "" : "s");
#undef SAY
    tow_srv_log(s, "limits:%s", line + 1);
}

/* ---- Start ---- */

/* Secrets (roster, instructor token, TLS key) readable by other users of
 * the machine are said on the log, with the fix. */
static void warn_if_shared(tow_srv *s, const char *path)
{
    struct stat st;
    if (path && stat(path, &st) == 0 && (st.st_mode & 077))
        tow_srv_log(s, "warning: %s can be read by other users of this machine: chmod 600 %s",
                    path, path);
}

/* The rules, roster, instructor token and house muscle; the folders. 0 or
 * -1 (said on the log). */
static int load(tow_srv *s)
{
    const tow_server_options *o = s->opt;
    tow_diag_list diag = {0};
    int rc = 0;
    if (tow_rules_load(o->rules_path, &s->rules, &diag) != 0) {
        print_diag(s, &diag);
        tow_srv_log(s, "the rules cannot be used; nothing is served");
        rc = -1;
    }
    tow_diag_free(&diag);
    if (rc == 0 && tow_roster_load(o->roster_path, o->allow_weak_tokens, &s->roster, &diag) != 0)
        rc = -1;
    print_diag(s, &diag);       /* errors, and warnings about weak tokens */
    tow_diag_free(&diag);
    if (rc == 0 && o->instructor_token_path &&
        tow_roster_load_instructor(&s->roster, o->instructor_token_path, o->allow_weak_tokens,
                                   &diag) != 0)
        rc = -1;
    print_diag(s, &diag);
    tow_diag_free(&diag);
    struct stat st;
    if (rc == 0) {
        warn_if_shared(s, o->roster_path);
        warn_if_shared(s, o->instructor_token_path);
        warn_if_shared(s, o->tls_key_path);
    }
    if (rc == 0 && tow_house_load(o->house_path, s->house_path, sizeof s->house_path,
                                  &s->house_model, &s->house, &diag) != 0)
        rc = -1;
    else if (rc == 0)
        s->have_house = 1;
    print_diag(s, &diag);
    tow_diag_free(&diag);
    if (rc == 0 && (stat(o->submissions_dir, &st) != 0 || !S_ISDIR(st.st_mode))) {
        tow_srv_log(s, "--submissions %s: no such folder (create it with mkdir)",
                    o->submissions_dir);
        rc = -1;
    } else if (rc == 0 && access(o->submissions_dir, W_OK | X_OK) != 0) {
        tow_srv_log(s, "--submissions %s: this user cannot write into it (%s)",
                    o->submissions_dir, strerror(errno));
        rc = -1;
    }
    struct stat sp;
    if (rc == 0 && stat(o->publish_dir, &sp) == 0 && sp.st_dev == st.st_dev &&
        sp.st_ino == st.st_ino) {
        tow_srv_log(s, "--publish %s is the submissions folder; choose another folder",
                    o->publish_dir);
        rc = -1;
    }
    if (o->has_deadline)
        tow_deadline_format(o->deadline, s->deadline_text, sizeof s->deadline_text);
    if (rc == 0) {
        /* Temporaries of uploads a SIGKILL interrupted (.NAME.msl.tmp.PID.N
         * whose PID is gone); a live `tow submit` beside us keeps its own. */
        int stale = tow_remove_stale_temps(o->submissions_dir);
        if (stale > 0)
            tow_srv_log(s, "removed %d temporar%s left in %s by an interrupted upload", stale,
                        stale == 1 ? "y" : "ies", o->submissions_dir);
    }
    if (rc == 0 && !(s->addrs = calloc(TOW_ADDR_SLOTS, sizeof *s->addrs))) {
        tow_srv_log(s, "out of memory");
        rc = -1;
    }
    if (rc == 0 && tow_vcache_init(&s->cache, TOW_VERDICT_CACHE) != 0) {
        tow_srv_log(s, "out of memory");
        rc = -1;
    }
    return rc;
}

/* The address to listen on, from a numeric IPv4 or IPv6 address. */
static int resolve(tow_srv *s, struct sockaddr_storage *addr, socklen_t *len, int *ipv6)
{
    struct addrinfo hints, *res = NULL;
    memset(&hints, 0, sizeof hints);
    hints.ai_family = AF_UNSPEC;
    hints.ai_socktype = SOCK_STREAM;
    hints.ai_flags = AI_NUMERICHOST | AI_PASSIVE | AI_NUMERICSERV;
    char port[16];
    snprintf(port, sizeof port, "%d", s->opt->port);
    int rc = getaddrinfo(s->opt->bind_addr, port, &hints, &res);
    if (rc != 0 || !res) {
        tow_srv_log(s, "--bind %s: not a numeric address (%s); give e.g. 127.0.0.1 (this "
                    "machine only), 0.0.0.0 (every network) or ::1", s->opt->bind_addr,
                    gai_strerror(rc));
        if (res)
            freeaddrinfo(res);
        return -1;
    }
    memcpy(addr, res->ai_addr, res->ai_addrlen);
    *len = res->ai_addrlen;
    *ipv6 = res->ai_family == AF_INET6;
    freeaddrinfo(res);
    return 0;
}

static void unload(tow_srv *s)
{
    if (s->have_house)
        tow_muscle_free(&s->house_model);
    tow_rules_free(&s->rules);
    tow_roster_free(&s->roster);
    tow_vcache_free(&s->cache);
    free(s->addrs);
    free(s->tls_cert);
    if (s->tls_key)
        memset(s->tls_key, 0, (size_t)s->tls_key_len);
    free(s->tls_key);
}

/* --tls-cert and --tls-key: both read, or neither given. 0 or -1 (said). */
static int load_tls(tow_srv *s)
{
    const tow_server_options *o = s->opt;
    if (!o->tls_cert_path && !o->tls_key_path)
        return 0;
    if (!o->tls_cert_path || !o->tls_key_path) {
        tow_srv_log(s, "TLS needs both --tls-cert FILE and --tls-key FILE");
        return -1;
    }
    if (MHD_is_feature_supported(MHD_FEATURE_TLS) != MHD_YES) {
        tow_srv_log(s, "this libmicrohttpd was built without TLS (GnuTLS), so --tls-cert cannot "
                    "be used; install Debian's libmicrohttpd12 (built with GnuTLS), or put a "
                    "TLS proxy in front of the server");
        return -1;
    }
    char err[300];
    long len;
    if (tow_read_file(o->tls_cert_path, 1L << 20, &s->tls_cert, &len, err, sizeof err) != 0) {
        tow_srv_log(s, "--tls-cert %s: %s", o->tls_cert_path, err);
        return -1;
    }
    if (tow_read_file(o->tls_key_path, 1L << 20, &s->tls_key, &s->tls_key_len, err,
                      sizeof err) != 0) {
        tow_srv_log(s, "--tls-key %s: %s", o->tls_key_path, err);
        return -1;
    }
    if (!strstr(s->tls_cert, "-----BEGIN CERTIFICATE-----") ||
        !strstr(s->tls_key, "PRIVATE KEY-----")) {
        tow_srv_log(s, "--tls-cert and --tls-key must be PEM files (-----BEGIN CERTIFICATE----- "
                    "and -----BEGIN ... PRIVATE KEY-----), e.g. made by openssl req -x509");
        return -1;
    }
    return 0;
}

/* Only this machine can reach addr (127.0.0.0/8, ::1, ::ffff:127.x). */
static int loopback(const struct sockaddr_storage *addr)
{
    if (addr->ss_family == AF_INET)
        return (ntohl(((const struct sockaddr_in *)addr)->sin_addr.s_addr) >> 24) == 127;
    const struct in6_addr *a6 = &((const struct sockaddr_in6 *)addr)->sin6_addr;
    return IN6_IS_ADDR_LOOPBACK(a6) || (IN6_IS_ADDR_V4MAPPED(a6) && a6->s6_addr[12] == 127);
}


/* Signals: blocked before MHD starts its threads, which inherit the mask,
 * so only the caller's sigtimedwait ever takes SIGTERM and SIGINT (stop);
 * old is the mask to restore. A client that goes away must not kill the
 * server with SIGPIPE. Both servers (tow serve, tow edit) start this way. */
void tow_server_block_signals(sigset_t *stop, sigset_t *old)
{
    sigemptyset(stop);
    sigaddset(stop, SIGTERM);
    sigaddset(stop, SIGINT);
    pthread_sigmask(SIG_BLOCK, stop, old);
    signal(SIGPIPE, SIG_IGN);
}

int tow_server_run(const tow_server_options *o)
{
    tow_srv s;
    memset(&s, 0, sizeof s);
    s.opt = o;
    pthread_mutex_init(&s.lock, NULL);
    pthread_mutex_init(&s.log_lock, NULL);
    pthread_mutex_init(&s.tournament_lock, NULL);
    atomic_init(&s.stopping, 0);
    atomic_init(&s.in_flight, 0);
    int status = 1;
    struct sockaddr_storage addr;
    socklen_t addr_len = 0;
    int ipv6 = 0;
    if (load(&s) != 0 || load_tls(&s) != 0 || resolve(&s, &addr, &addr_len, &ipv6) != 0) {
        unload(&s);
        return 1;
    }
    sigset_t stop, old;
    tow_server_block_signals(&stop, &old);

    unsigned flags = MHD_USE_THREAD_PER_CONNECTION | MHD_USE_INTERNAL_POLLING_THREAD |
                     MHD_USE_POLL | MHD_USE_ITC | MHD_USE_ERROR_LOG | (ipv6 ? MHD_USE_IPv6 : 0) |
                     (s.tls_cert ? MHD_USE_TLS : 0);
    /* One address gets --per-ip connections served and a few more answered
     * 503 (on_connection, routes.c); past those MHD closes them at once. */
    struct MHD_OptionItem tls[] = {
        {MHD_OPTION_HTTPS_MEM_CERT, 0, s.tls_cert},
        {MHD_OPTION_HTTPS_MEM_KEY, 0, s.tls_key},
        {MHD_OPTION_END, 0, NULL},
    };
    s.daemon = MHD_start_daemon(
        flags, (uint16_t)o->port, NULL, NULL, tow_route_request, &s,
        MHD_OPTION_EXTERNAL_LOGGER, mhd_log, &s,        /* first, to get every message */
        MHD_OPTION_SOCK_ADDR, (struct sockaddr *)&addr,
        MHD_OPTION_CONNECTION_LIMIT, (unsigned)o->max_connections,
        MHD_OPTION_PER_IP_CONNECTION_LIMIT, (unsigned)(o->per_ip + TOW_SERVER_PER_IP_SPARE),
        MHD_OPTION_CONNECTION_TIMEOUT, (unsigned)o->idle_timeout_s,
        MHD_OPTION_NOTIFY_COMPLETED, tow_route_completed, &s,
        MHD_OPTION_NOTIFY_CONNECTION, on_connection, &s,
        MHD_OPTION_ARRAY, s.tls_cert ? tls : tls + 2,
        MHD_OPTION_END);
    const union MHD_DaemonInfo *di =
        s.daemon ? MHD_get_daemon_info(s.daemon, MHD_DAEMON_INFO_BIND_PORT) : NULL;
    if (!s.daemon || !di) {
        tow_srv_log(&s, "cannot listen on %s port %d (in use? try another --port, or --port 0 "
                    "for any free one)", o->bind_addr, o->port);
        if (s.daemon)
            MHD_stop_daemon(s.daemon);
        pthread_sigmask(SIG_SETMASK, &old, NULL);
        unload(&s);
        return 1;
    }
    char url[128];
    snprintf(url, sizeof url, ipv6 ? "%s://[%s]:%u/" : "%s://%s:%u/",
             s.tls_cert ? "https" : "http", o->bind_addr, (unsigned)di->port);
    if (!loopback(&addr) && !s.tls_cert)
        tow_srv_log(&s, "warning: --bind %s without TLS: every token, uploaded entry and page "
                    "travels in clear over the network, where anyone on its path can read a "
                    "token and submit as that student; give --tls-cert FILE --tls-key FILE (or "
                    "put a TLS proxy in front)", o->bind_addr);
    tow_srv_log(&s, "%d students, rules %s, house %s, submissions %s, %s%s%s", s.roster.count,
                s.rules.path, s.house_path, o->submissions_dir,
                o->has_deadline ? "deadline " : "no deadline", s.deadline_text,
                s.tls_cert ? ", TLS" : "");
    if (o->out) {
        fprintf(o->out, "listening on %s\n", url);
        fflush(o->out);
    }

    int sig = 0;
    while (sig != SIGTERM && sig != SIGINT) {
        struct timespec wait = {0, (long)(REAP_INTERVAL_S * 1e9)};
        sig = sigtimedwait(&stop, NULL, &wait);
        reap(&s);
        log_refusals(&s, 0);
    }
    atomic_store(&s.stopping, 1);
    MHD_socket listen = MHD_quiesce_daemon(s.daemon);
    if (listen != MHD_INVALID_SOCKET)
        close(listen);          /* no new connection from here on */
    tow_srv_log(&s, "%s: stopping; answering %d request%s in flight", strsignal(sig),
                atomic_load(&s.in_flight), atomic_load(&s.in_flight) == 1 ? "" : "s");
    /* Requests in flight are answered; one still arriving is bounded by
     * the request timeout, and the reaper keeps running meanwhile. */
    double give_up = tow_now_s() + o->request_timeout_s + o->idle_timeout_s + 5;
    while (atomic_load(&s.in_flight) > 0 && tow_now_s() < give_up) {
        struct timespec nap = {0, 20 * 1000 * 1000};
        nanosleep(&nap, NULL);
        reap(&s);
        log_refusals(&s, 0);
    }
    MHD_stop_daemon(s.daemon);
    log_refusals(&s, 1);
    tow_srv_log(&s, "stopped");
    status = 0;
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    unload(&s);
    pthread_mutex_destroy(&s.lock);
    pthread_mutex_destroy(&s.log_lock);
    pthread_mutex_destroy(&s.tournament_lock);
    return status;
}
