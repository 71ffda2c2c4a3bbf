/* page_assets.h - the files of report/page/, compiled in by scripts/embed
 * (the Makefile's rule for $(BUILD)/gen/report_assets.c). Each array is
 * NUL-terminated; _len is its size without the NUL. */
#ifndef TOW_PAGE_ASSETS_H
#define TOW_PAGE_ASSETS_H

extern const unsigned char tow_asset_page_css[];
extern const unsigned long tow_asset_page_css_len;
extern const unsigned char tow_asset_chart_js[];
extern const unsigned long tow_asset_chart_js_len;
extern const unsigned char tow_asset_viewer_js[];
extern const unsigned long tow_asset_viewer_js_len;
extern const unsigned char tow_asset_entry_js[];
extern const unsigned long tow_asset_entry_js_len;
extern const unsigned char tow_asset_page_js[];
extern const unsigned long tow_asset_page_js_len;

#endif
