/* cmd_serve.c - `tow serve`: the class's submission server.
 *
 * Options only; the server is the library's (server/tow_server.h). */
#include "cli_util.h"
#include "commands.h"
#include "tow_bracket.h"
#include "tow_server.h"

#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PROG "tow serve"

static void usage(FILE *out)
{
    fprintf(out,
            "usage: tow serve --submissions DIR --roster FILE [--port N] [--bind ADDR]\n"
            "                 [--deadline ISO-8601] [--instructor-token-file F] [options]\n\n"
            "A web server for the class: students upload their entry with their token\n"
            "(a form at /, or POST /api/submit); each upload is checked at once exactly\n"
            "as `tow check` checks a file and, when legal, stored as DIR/NAME.msl exactly\n"
            "as `tow submit --as NAME` stores it (atomic, earlier versions kept as\n"
            "NAME.msl.~N~). NAME is the student's roster name. A student's page lists\n"
            "their versions, verdicts and qualifying pull; the instructor's page lists the\n"
            "class, flags duplicate entries and publishes the tournament at /results/.\n\n"
            "  --submissions DIR  the submissions folder (must exist)\n"
            "  --roster FILE      one student a line: NAME TOKEN (# comments); make one\n"
            "                     with `tow roster NAME... > roster.txt`\n"
            "  --port N           TCP port (default %d; 0: any free port)\n"
            "  --bind ADDR        numeric address to listen on (default %s: this\n"
            "                     machine only; 0.0.0.0 for the class's network)\n"
            "  --deadline T       refuse uploads after T (403), e.g. 2025-05-01T17:00:00Z,\n"
            "                     2025-05-01T17:00+02:00, or 2025-05-01T17:00 (local time)\n"
            "  --instructor-token-file F\n"
            "                     the instructor's token (first line of F); without it\n"
            "                     there is no instructor page\n"
            "  --publish DIR      where the tournament page goes (default results)\n"
            "  --rules FILE       rules file (default: the shipped constraints/rules.txt)\n"
            "  --house FILE       house muscle (default: the shipped constraints/house.msl)\n"
            "  --max-body BYTES   request body limit, 413 above (default %ld)\n"
            "  --connections N    open connections at once (default %d)\n"
            "  --per-ip N         connections at once from one address (default %d; a class\n"
            "                     behind one NAT address needs about 2 per student); the\n"
            "                     next %d are answered 503 with Retry-After, more are closed\n"
            "  --rate N           uploads per student per minute, in bursts of N (default %d);\n"
            "                     views of a student's versions (/me) have the same rate\n"
            "  --max-versions N   versions kept per student (default %d; 0: no limit; at\n"
            "                     least 2): older ones are moved to DIR/archive/, never deleted\n"
            "  --timeout S        close a connection silent for S seconds (default %d)\n"
            "  --request-timeout S  cut off a request still arriving after S seconds\n"
            "                     (default %d)\n"
            "  --header-timeout S cut off a request whose headers are not all in after S\n"
            "                     seconds (default %d)\n"
            "  --tls-cert FILE --tls-key FILE\n"
            "                     serve HTTPS with this PEM certificate and private key\n"
            "  --allow-weak-tokens  accept roster tokens under 128 bits (22 characters),\n"
            "                     with a warning, instead of refusing to start\n"
            "  --jobs N           matches in parallel when the tournament runs (default: all\n"
            "                     cores)\n"
            "  --help             this text\n\n"
            "Prints `listening on http://ADDR:PORT/` (https with TLS) on stdout once it\n"
            "serves; the log (one line per request, never a token; refusals counted once\n"
            "a second) goes to stderr. Wrong tokens from one address are throttled (429,\n"
            "Retry-After). Without TLS, off loopback, tokens travel in clear: it warns.\n"
            "SIGTERM or SIGINT (Ctrl-C): stop accepting, answer the requests in flight,\n"
            "exit.\n\n"
            "Exit status: 0 stopped by SIGTERM or SIGINT, 1 cannot start (roster, rules,\n"
            "folder or port: the log says which and what to do), 2 wrong call.\n",
            TOW_SERVER_DEFAULT_PORT, TOW_SERVER_DEFAULT_BIND, TOW_SERVER_DEFAULT_MAX_BODY,
            TOW_SERVER_DEFAULT_CONNECTIONS, TOW_SERVER_DEFAULT_PER_IP, TOW_SERVER_PER_IP_SPARE,
            TOW_SERVER_DEFAULT_RATE, TOW_SERVER_DEFAULT_MAX_VERSIONS, TOW_SERVER_DEFAULT_IDLE_S, TOW_SERVER_DEFAULT_REQUEST_S,
            TOW_SERVER_DEFAULT_HEADER_S);
}

/* Option c (of cmd_serve's table) with value v into o: 1 when it is one of
 * these, 0 when not, -1 after printing why the value is wrong. */
static int serve_option(int c, const char *v, tow_server_options *o)
{
    long n;
    char err[300];
    switch (c) {
    case 's': o->submissions_dir = v; break;
    case 'r': o->roster_path = v; break;
    case 'b': o->bind_addr = v; break;
    case 'i': o->instructor_token_path = v; break;
    case 'P': o->publish_dir = v; break;
    case 'R': o->rules_path = v; break;
    case 'H': o->house_path = v; break;
    case 'p': return cli_int("serve", "--port", v, 0, 65535, &o->port) ? -1 : 1;
    case 'd':
        if (tow_deadline_parse(v, &o->deadline, err, sizeof err) != 0) {
            fprintf(stderr, PROG ": --deadline %s\n", err);
            return -1;
        }
        o->has_deadline = 1;
        break;
    case 'm':
        if (cli_long("serve", "--max-body", v, 1024, 64L * 1024 * 1024, &n))
            return -1;
        o->max_body_bytes = n;
        break;
    case 'c': return cli_int("serve", "--connections", v, 1, 100000, &o->max_connections) ? -1 : 1;
    case 'a': return cli_int("serve", "--rate", v, 1, 1000000, &o->rate_per_minute) ? -1 : 1;
    case 't': return cli_int("serve", "--timeout", v, 1, 86400, &o->idle_timeout_s) ? -1 : 1;
    case 'T':
        return cli_int("serve", "--request-timeout", v, 1, 86400, &o->request_timeout_s) ? -1 : 1;
    case 'j': return cli_int("serve", "--jobs", v, 1, 1024, &o->threads) ? -1 : 1;
    case 'I': return cli_int("serve", "--per-ip", v, 1, 100000, &o->per_ip) ? -1 : 1;
    case 'E':
        return cli_int("serve", "--header-timeout", v, 1, 86400, &o->header_timeout_s) ? -1 : 1;
    case 'C': o->tls_cert_path = v; break;
    case 'K': o->tls_key_path = v; break;
    case 'W': o->allow_weak_tokens = 1; break;
    case 'V':
        if (cli_int("serve", "--max-versions", v, 0, 1000000, &o->max_versions))
            return -1;
        if (o->max_versions == 1) {
            fprintf(stderr, PROG ": --max-versions 1: keep at least 2 (the current entry and "
                    "the newest kept one), or 0 for no limit\n");
            return -1;
        }
        break;
    default:
        return 0;
    }
    return 1;
}

int cmd_serve(int argc, char **argv)
{
    static const struct option opts[] = {
        {"submissions", required_argument, NULL, 's'},
        {"roster", required_argument, NULL, 'r'},
        {"port", required_argument, NULL, 'p'},
        {"bind", required_argument, NULL, 'b'},
        {"deadline", required_argument, NULL, 'd'},
        {"instructor-token-file", required_argument, NULL, 'i'},
        {"publish", required_argument, NULL, 'P'},
        {"rules", required_argument, NULL, 'R'},
        {"house", required_argument, NULL, 'H'},
        {"max-body", required_argument, NULL, 'm'},
        {"connections", required_argument, NULL, 'c'},
        {"rate", required_argument, NULL, 'a'},
        {"timeout", required_argument, NULL, 't'},
        {"request-timeout", required_argument, NULL, 'T'},
        {"jobs", required_argument, NULL, 'j'},
        {"per-ip", required_argument, NULL, 'I'},
        {"header-timeout", required_argument, NULL, 'E'},
        {"tls-cert", required_argument, NULL, 'C'},
        {"tls-key", required_argument, NULL, 'K'},
        {"allow-weak-tokens", no_argument, NULL, 'W'},
        {"max-versions", required_argument, NULL, 'V'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    tow_server_options o;
    tow_server_default_options(&o);
    o.threads = tow_match_default_threads();
    int c;
    cli_getopt_reset();
    while ((c = getopt_long(argc, argv, ":h", opts, NULL)) != -1) {
        int handled = serve_option(c, optarg, &o);
        if (handled < 0)
            return 2;
        if (handled)
            continue;
        if (c == 'h') {
            usage(stdout);
            return 0;
        }
        cli_bad_option_among("serve", c, argc, argv, opts);
        return 2;
    }
    if (optind < argc) {
        fprintf(stderr, PROG ": unexpected argument '%s'; see 'tow serve --help'\n", argv[optind]);
        return 2;
    }
    if (!o.submissions_dir || !o.roster_path) {
        fprintf(stderr, PROG ": %s is required; see 'tow serve --help'\n",
                !o.submissions_dir ? "--submissions DIR" : "--roster FILE");
        return 2;
    }
    if (!o.tls_cert_path != !o.tls_key_path) {
        fprintf(stderr, PROG ": --tls-cert and --tls-key go together (a certificate and its "
                        "private key); see 'tow serve --help'\n");
        return 2;
    }
    return tow_server_run(&o);
}
