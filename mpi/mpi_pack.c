/* mpi_pack.c - match results and trajectories as bytes (tow_mpi.h).
 *
 * A record is a header (job index, then how much follows the struct), the
 * struct's bytes exactly as in memory, then the failure text or the
 * trajectory rows. memcpy in and out: the buffer has no alignment, and the
 * doubles arrive with every bit they left with. */
#include "tow_mpi.h"

#include <stdlib.h>
#include <string.h>

typedef struct {
    int32_t index;                  /* job index in the batch */
    int32_t tail;                   /* result: 0 for no failure text, else its length + 1
                                       (sent without the NUL); trajectory: its row count */
} record_head;

/* ---- Results ---- */

size_t tow_mpi_result_bytes(const tow_match_result *r)
{
    return sizeof(record_head) + sizeof *r + (r->failure ? strlen(r->failure) : 0);
}

size_t tow_mpi_pack_result(unsigned char *buf, int index, const tow_match_result *r)
{
    size_t flen = r->failure ? strlen(r->failure) : 0;
    record_head h = {index, r->failure ? (int32_t)flen + 1 : 0};
    memcpy(buf, &h, sizeof h);
    memcpy(buf + sizeof h, r, sizeof *r);
    if (flen)
        memcpy(buf + sizeof h + sizeof *r, r->failure, flen);
    return sizeof h + sizeof *r + flen;
}

size_t tow_mpi_unpack_result(const unsigned char *buf, size_t len, int *index,
                             tow_match_result *r)
{
    record_head h;
    if (len < sizeof h + sizeof *r)
        return 0;
    memcpy(&h, buf, sizeof h);
    size_t flen = h.tail > 0 ? (size_t)h.tail - 1 : 0;
    if (h.tail < 0 || len - sizeof h - sizeof *r < flen)
        return 0;
    memcpy(r, buf + sizeof h, sizeof *r);
    /* The sender's pointers mean nothing here. */
    r->failure = NULL;
    memset(&r->trajectory, 0, sizeof r->trajectory);
    if (h.tail > 0) {
        r->failure = malloc(flen + 1);
        if (!r->failure)
            return 0;
        memcpy(r->failure, buf + sizeof h + sizeof *r, flen);
        r->failure[flen] = '\0';
    }
    *index = h.index;
    return sizeof h + sizeof *r + flen;
}

/* ---- Trajectories ---- */

size_t tow_mpi_trajectory_bytes(const tow_trajectory *t)
{
    return sizeof(record_head) + (size_t)(t->count > 0 ? t->count : 0) * sizeof *t->rows;
}

size_t tow_mpi_pack_trajectory(unsigned char *buf, int index, const tow_trajectory *t)
{
    int count = t->count > 0 ? t->count : 0;
    record_head h = {index, count};
    memcpy(buf, &h, sizeof h);
    if (count)
        memcpy(buf + sizeof h, t->rows, (size_t)count * sizeof *t->rows);
    return sizeof h + (size_t)count * sizeof *t->rows;
}

size_t tow_mpi_unpack_trajectory(const unsigned char *buf, size_t len, int *index,
                                 tow_trajectory *t)
{
    record_head h;
    memset(t, 0, sizeof *t);
    if (len < sizeof h)
        return 0;
    memcpy(&h, buf, sizeof h);
    if (h.tail < 0 || (len - sizeof h) / sizeof *t->rows < (size_t)h.tail)
        return 0;
    if (h.tail > 0) {
        t->rows = malloc((size_t)h.tail * sizeof *t->rows);
        if (!t->rows)
            return 0;
        memcpy(t->rows, buf + sizeof h, (size_t)h.tail * sizeof *t->rows);
        t->count = t->capacity = h.tail;
    }
    *index = h.index;
    return sizeof h + (size_t)h.tail * sizeof *t->rows;
}
