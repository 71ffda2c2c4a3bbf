/* respond.c - every answer the server gives, with its headers
 * (server_internal.h).
 *
 * One place sets what every response carries: the content type, no
 * sniffing, no framing, no referrer (a URL must never carry anything to
 * another site), no caching of pages that show a student's entries, and a
 * Content-Security-Policy that lets our pages run no script at all. */
#include "server_internal.h"

#include <jansson.h>
#include <stdlib.h>
#include <string.h>

/* Our pages: no script, inline style only, forms post to us. */
#define CSP_PAGES "default-src 'none'; style-src 'unsafe-inline'; form-action 'self'; " \
                  "base-uri 'none'; frame-ancestors 'none'"

/* The live editor's page: its own scripts and style (served by us), and
 * requests to us. */
#define CSP_EDITOR "default-src 'none'; script-src 'self'; style-src 'self' 'unsafe-inline'; " \
                   "connect-src 'self'; img-src 'self' data:; base-uri 'none'; " \
                   "form-action 'none'; frame-ancestors 'none'"

static int editor_kind(const char *kind)
{
    return !strcmp(kind, "editor") || !strcmp(kind, "js") || !strcmp(kind, "css");
}

static const char *content_type(const char *kind)
{
    if (!strcmp(kind, "js"))
        return "text/javascript; charset=utf-8";
    if (!strcmp(kind, "css"))
        return "text/css; charset=utf-8";
    if (!strcmp(kind, "html") || !strcmp(kind, "editor"))
        return "text/html; charset=utf-8";
    if (!strcmp(kind, "json"))
        return "application/json";
    if (!strcmp(kind, "xml"))
        return "application/xml";
    if (!strcmp(kind, "icon"))
        return "image/x-icon";
    return "text/plain; charset=utf-8";
}

enum MHD_Result tow_respond_with(struct MHD_Connection *c, tow_request *r, unsigned status,
                                 const char *kind, const char *body, size_t len,
                                 const char *const *headers)
{
    /* JSON ends with a newline, as `tow check --json` prints it. */
    char *copy = NULL;
    if (!strcmp(kind, "json") && (len == 0 || body[len - 1] != '\n')) {
        if (!(copy = malloc(len + 1)))
            return MHD_NO;
        memcpy(copy, body, len);
        copy[len++] = '\n';
        body = copy;
    }
    struct MHD_Response *resp =
        MHD_create_response_from_buffer(len, (void *)body, MHD_RESPMEM_MUST_COPY);
    free(copy);
    if (!resp)
        return MHD_NO;
    int bad = MHD_add_response_header(resp, "Content-Type", content_type(kind)) != MHD_YES;
    bad |= MHD_add_response_header(resp, "X-Content-Type-Options", "nosniff") != MHD_YES;
    bad |= MHD_add_response_header(resp, "X-Frame-Options", "DENY") != MHD_YES;
    bad |= MHD_add_response_header(resp, "Referrer-Policy", "no-referrer") != MHD_YES;
    bad |= MHD_add_response_header(resp, "Cache-Control", "no-store") != MHD_YES;
    bad |= MHD_add_response_header(resp, "Content-Security-Policy",
                                   editor_kind(kind) ? CSP_EDITOR : CSP_PAGES) != MHD_YES;
    for (int i = 0; headers && headers[i]; i += 2)
        bad |= MHD_add_response_header(resp, headers[i], headers[i + 1]) != MHD_YES;
    /* Stopping: tell keep-alive clients to go, so the connection closes
     * as soon as this answer is sent. */
    if (r && atomic_load(&r->srv->stopping))
        bad |= MHD_add_response_header(resp, "Connection", "close") != MHD_YES;
    enum MHD_Result rc = bad ? MHD_NO : MHD_queue_response(c, status, resp);
    MHD_destroy_response(resp);
    if (r && rc == MHD_YES) {
        r->queued = 1;
        r->status = status;
    }
    return rc;
}

enum MHD_Result tow_respond(struct MHD_Connection *c, tow_request *r, unsigned status,
                            const char *kind, const char *body, size_t len)
{
    return tow_respond_with(c, r, status, kind, body, len, NULL);
}

static const char *reason(unsigned status)
{
    switch (status) {
    case 400: return "Bad request";
    case 401: return "Who are you?";
    case 403: return "Not allowed";
    case 404: return "Not found";
    case 405: return "Method not allowed";
    case 409: return "Busy";
    case 413: return "Too large";
    case 415: return "Unsupported body";
    case 429: return "Too many uploads";
    case 503: return "Stopping";
    default: return status >= 500 ? "Server error" : "Error";
    }
}

enum MHD_Result tow_respond_error(struct MHD_Connection *c, tow_request *r, unsigned status,
                                  const char *message)
{
    const char *auth[] = {"WWW-Authenticate", "Bearer realm=\"tow\"", NULL};
    return tow_respond_error_with(c, r, status, message, status == 401 ? auth : NULL);
}

char *tow_error_json(unsigned status, const char *message)
{
    tow_json b = {0};
    json_t *o = tow_json_object(&b);
    tow_json_set(&b, o, "error", tow_json_str(message));
    tow_json_set(&b, o, "status", json_integer((int)status));
    return tow_json_dump(&b, o, JSON_COMPACT);
}

enum MHD_Result tow_respond_error_with(struct MHD_Connection *c, tow_request *r,
                                       unsigned status, const char *message,
                                       const char *const *extra)
{
    if (r->api) {
        char *text = tow_error_json(status, message);
        enum MHD_Result rc = text ? tow_respond_with(c, r, status, "json", text, strlen(text),
                                                     extra)
                                  : MHD_NO;
        free(text);
        return rc;
    }
    char code[16];
    snprintf(code, sizeof code, "%u", status);
    tow_strbuf body = {0};
    tow_page_value v[] = {{"status", code, NULL}, {"reason", reason(status), NULL},
                          {"message", message, NULL}};
    char *page = NULL;
    if (tow_page_render(&body, "error.html", v, 3) == 0) {
        char *b = tow_strbuf_finish(&body);
        page = b ? tow_page_wrap(reason(status), b) : NULL;
        free(b);
    } else {
        tow_strbuf_free(&body);
    }
    enum MHD_Result rc = page ? tow_respond_with(c, r, status, "html", page, strlen(page), extra)
                              : MHD_NO;
    free(page);
    return rc;
}
