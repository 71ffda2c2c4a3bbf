/* submit.c - `tow submit`'s workflow as one call (tow_entry.h): the entry
 * read once, judged, and when legal stored by the submission store, so
 * what is judged is what is stored. The command only parses and prints. */
#include "tow_entry.h"

#include <string.h>

int tow_submit(const char *spec, const char *dir, const char *name, const tow_rules *rules,
               tow_submission *out, tow_diag_list *diag)
{
    memset(out, 0, sizeof *out);
    out->outcome = "stored";
    tow_entry_options opt = {.rules = rules};
    char label[TOW_STORE_NAME_MAX + 8];
    /* the entry is judged under the name of the file it is stored as */
    if (tow_store_label(name, label, sizeof label) < 0 ||
        tow_entry_load_alone(spec, label, &opt, &out->entry) < 0) {
        out->status = 2;
        out->outcome = "failed";
        return -1;
    }
    if (out->entry.report.read_failed) {
        out->status = 2;
        out->outcome = "unreadable";
    } else if (!out->entry.report.valid) {
        out->status = 1;
        out->outcome = "refused";
    } else if (tow_store_submission(dir, name, out->entry.text, out->entry.bytes, &out->stored,
                                    diag) < 0) {
        out->status = 2;
        out->outcome = "failed";
    } else if (out->stored.unchanged) {
        out->outcome = "unchanged";
    }
    return 0;
}

void tow_submission_free(tow_submission *s)
{
    tow_entry_free(&s->entry);
}
