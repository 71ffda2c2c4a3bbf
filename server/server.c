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
#include <netdb.h>
#include <signal.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#define REAP_INTERVAL_S 0.25        /* how often the reaper looks */

void tow_server_default_options(tow_server_options *o)
{
    memset(o, 0, sizeof *o);
    o->bind_addr = TOW_SERVER_DEFAULT_BIND;
    o->port = TOW_SERVER_DEFAULT_PORT;
    o->publish_dir = "results";
    o->max_body_bytes = TOW_SERVER_DEFAULT_MAX_BODY;
    o->max_connections = TOW_SERVER_DEFAULT_CONNECTIONS;
    o->rate_per_minute = TOW_SERVER_DEFAULT_RATE;
    o->idle_timeout_s = TOW_SERVER_DEFAULT_IDLE_S;
    o->request_timeout_s = TOW_SERVER_DEFAULT_REQUEST_S;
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

/* MHD's own messages (a failed bind, a connection limit reached). */
static void mhd_log(void *cls, const char *fmt, va_list ap)
{
    tow_srv *s = cls;
    char msg[512];
    vsnprintf(msg, sizeof msg, fmt, ap);
    size_t n = strlen(msg);
    while (n > 0 && (msg[n - 1] == '\n' || msg[n - 1] == '\r'))
        msg[--n] = '\0';
    tow_srv_log(s, "libmicrohttpd: %s", msg);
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
        pthread_mutex_lock(&s->lock);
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

/* Cut off every request still arriving after the request timeout: shutting
 * the socket down wakes its thread, which sees the end and closes it. */
static void reap(tow_srv *s)
{
    double now = tow_now_s();
    int cut = 0;
    pthread_mutex_lock(&s->lock);
    for (tow_conn *k = s->conns; k; k = k->next)
        if (k->receiving && !k->reaped && now - k->request_started_s > s->opt->request_timeout_s) {
            shutdown(k->fd, SHUT_RDWR);
            k->reaped = 1;
            cut++;
        }
    pthread_mutex_unlock(&s->lock);
    if (cut)
        tow_srv_log(s, "cut off %d request%s still arriving after %d s", cut, cut == 1 ? "" : "s",
                    s->opt->request_timeout_s);
}

/* ---- Start ---- */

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
    if (rc == 0 && tow_roster_load(o->roster_path, &s->roster, &diag) != 0)
        rc = -1;
    print_diag(s, &diag);       /* errors, and warnings about weak tokens */
    tow_diag_free(&diag);
    if (rc == 0 && o->instructor_token_path &&
        tow_roster_load_instructor(&s->roster, o->instructor_token_path, &diag) != 0)
        rc = -1;
    print_diag(s, &diag);
    tow_diag_free(&diag);
    struct stat st;
    if (rc == 0 && stat(o->roster_path, &st) == 0 && (st.st_mode & 077))
        tow_srv_log(s, "warning: %s can be read by other users of this machine: "
                    "chmod 600 %s", o->roster_path, o->roster_path);
    int house = rc == 0 ? tow_house_load(o->house_path, &s->house_model, &s->house,
                                         s->house_path, sizeof s->house_path, &diag)
                        : -1;
    if (rc == 0 && house == -1)
        tow_srv_log(s, "cannot find the house muscle (constraints/house.msl beside the "
                    "program); give --house FILE");
    else if (rc == 0 && house == -2)
        print_diag(s, &diag);
    if (rc == 0 && house != 0)
        rc = -1;
    s->have_house = house == 0;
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
    if (rc == 0 && !(s->cache = calloc(TOW_VERDICT_CACHE, sizeof *s->cache))) {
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
    free(s->cache);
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
    if (load(&s) != 0 || resolve(&s, &addr, &addr_len, &ipv6) != 0) {
        unload(&s);
        return 1;
    }
    /* Signals: blocked here before MHD starts its threads, which inherit
     * the mask, so only sigtimedwait below ever takes them. A client that
     * goes away must not kill the server with SIGPIPE. */
    sigset_t stop, old;
    sigemptyset(&stop);
    sigaddset(&stop, SIGTERM);
    sigaddset(&stop, SIGINT);
    pthread_sigmask(SIG_BLOCK, &stop, &old);
    signal(SIGPIPE, SIG_IGN);

    unsigned flags = MHD_USE_THREAD_PER_CONNECTION | MHD_USE_INTERNAL_POLLING_THREAD |
                     MHD_USE_POLL | MHD_USE_ITC | MHD_USE_ERROR_LOG | (ipv6 ? MHD_USE_IPv6 : 0);
    s.daemon = MHD_start_daemon(
        flags, (uint16_t)o->port, NULL, NULL, tow_route_request, &s,
        MHD_OPTION_EXTERNAL_LOGGER, mhd_log, &s,        /* first, to get every message */
        MHD_OPTION_SOCK_ADDR, (struct sockaddr *)&addr,
        MHD_OPTION_CONNECTION_LIMIT, (unsigned)o->max_connections,
        MHD_OPTION_CONNECTION_TIMEOUT, (unsigned)o->idle_timeout_s,
        MHD_OPTION_NOTIFY_COMPLETED, tow_route_completed, &s,
        MHD_OPTION_NOTIFY_CONNECTION, on_connection, &s,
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
    snprintf(url, sizeof url, ipv6 ? "http://[%s]:%u/" : "http://%s:%u/", o->bind_addr,
             (unsigned)di->port);
    tow_srv_log(&s, "%d students, rules %s, house %s, submissions %s, %s%s", s.roster.count,
                s.rules.path, s.house_path, o->submissions_dir,
                o->has_deadline ? "deadline " : "no deadline", s.deadline_text);
    if (o->out) {
        fprintf(o->out, "listening on %s\n", url);
        fflush(o->out);
    }

    int sig = 0;
    while (sig != SIGTERM && sig != SIGINT) {
        struct timespec wait = {0, (long)(REAP_INTERVAL_S * 1e9)};
        sig = sigtimedwait(&stop, NULL, &wait);
        reap(&s);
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
    }
    MHD_stop_daemon(s.daemon);
    tow_srv_log(&s, "stopped");
    status = 0;
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    unload(&s);
    pthread_mutex_destroy(&s.lock);
    pthread_mutex_destroy(&s.log_lock);
    pthread_mutex_destroy(&s.tournament_lock);
    return status;
}
