/* page_assets.h - the files of report/page/ (the pages' scripts and style),
 * compiled in by scripts/embed-pages (the Makefile's rule for
 * $(BUILD)/gen/report_assets.c), so the pages stay one self-contained file
 * and nobody copies JavaScript into C strings by hand. */
#ifndef TOW_PAGE_ASSETS_H
#define TOW_PAGE_ASSETS_H

#include <stddef.h>

typedef struct {
    const char *name;                   /* file name, e.g. "chart.js" */
    const unsigned char *data;          /* its bytes, NUL-terminated */
    size_t size;                        /* their number, without the NUL */
} tow_report_asset;

extern const tow_report_asset tow_report_assets[];  /* ends with {NULL, NULL, 0} */

/* The embedded file named name; a missing one is a build error caught by
 * the tests (an empty asset, so the page still loads). */
const tow_report_asset *tow_report_asset_find(const char *name);

#endif
