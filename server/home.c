/* home.c - the front page (server_internal.h): the upload form, usable
 * without JavaScript, and the forms that open a student's and the
 * instructor's pages. No token is ever in it. */
#include "server_internal.h"

#include <stdlib.h>
#include <string.h>

enum MHD_Result tow_handle_home(struct MHD_Connection *c, tow_request *r)
{
    tow_srv *s = r->srv;
    char deadline[160], limit[64];
    if (!s->deadline_text[0])
        snprintf(deadline, sizeof deadline, "Uploads are open (no deadline).");
    else if (time(NULL) > s->opt->deadline)
        snprintf(deadline, sizeof deadline, "The deadline was %s: uploads are closed.",
                 s->deadline_text);
    else
        snprintf(deadline, sizeof deadline, "Deadline: %s.", s->deadline_text);
    snprintf(limit, sizeof limit, "%ld KiB", s->opt->max_body_bytes / 1024);
    tow_page_value v[] = {{"deadline", deadline, NULL}, {"limit", limit, NULL}};
    tow_strbuf b = {0};
    char *page = NULL;
    if (tow_page_render(&b, "home.html", v, 2) == 0) {
        char *body = tow_strbuf_finish(&b);
        page = body ? tow_page_wrap("Submit your muscle", body) : NULL;
        free(body);
    } else {
        tow_strbuf_free(&b);
    }
    enum MHD_Result rc = page ? tow_respond(c, r, 200, "html", page, strlen(page))
                              : tow_respond_error(c, r, 500, "the page could not be made");
    free(page);
    return rc;
}
