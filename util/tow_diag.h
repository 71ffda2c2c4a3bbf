/* tow_diag.h - diagnostics: errors and warnings that name a file and a line.
 *
 * Every stage (reader, checker, model builder, simulator) reports problems
 * into a tow_diag_list instead of printing, so that the command-line layer
 * decides how to show them (terminal text or JSON) and nothing is lost. */
#ifndef TOW_DIAG_H
#define TOW_DIAG_H

#include <stdio.h>

typedef enum {
    TOW_DIAG_WARNING = 0,   /* something the user should hear about; work goes on */
    TOW_DIAG_ERROR   = 1    /* the input cannot be used */
} tow_diag_level;

typedef struct {
    tow_diag_level level;   /* warning or error */
    char *file;             /* file the problem is in (owned; NULL if none) */
    int line;               /* 1-based line in that file (0 if not tied to a line) */
    char *message;          /* what is wrong and what to do (owned) */
} tow_diag;

typedef struct {
    int count;              /* number of diagnostics held */
    int capacity;           /* allocated slots in items */
    int error_count;        /* how many of them are errors */
    tow_diag *items;        /* the diagnostics, in the order they were found */
} tow_diag_list;

/* Append a diagnostic; file may be NULL, line may be 0. printf-style message. */
void tow_diag_add(tow_diag_list *list, tow_diag_level level, const char *file,
                  int line, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));

/* Print every diagnostic as "file:line: error: message" (GCC style). */
void tow_diag_print(const tow_diag_list *list, FILE *out);

/* Move all diagnostics of src to the end of dst (src becomes empty). */
void tow_diag_move(tow_diag_list *dst, tow_diag_list *src);

void tow_diag_free(tow_diag_list *list);

#endif
