/* pdf_print.h - a page printed to PDF by headless Chromium (`tow report`'s
 * lab-report draft). Chromium runs as a subprocess ($TOW_CHROMIUM, else
 * chromium, else chromium-browser) with a fresh profile, no network
 * services, and a time limit; its exit status and its output are checked. */
#ifndef TOW_PDF_PRINT_H
#define TOW_PDF_PRINT_H

#include <stddef.h>

/* Print the page at html_path (an absolute path) to a PDF; *pdf receives the
 * bytes (caller frees), *len their number. 0, or -1 after printing why
 * (prefixed "tow CMD:") and what to do. */
int pdf_print(const char *cmd, const char *html_path, char **pdf, long *len);

#endif
