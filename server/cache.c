/* cache.c - the verdict cache: least recently used out first
 * (server_internal.h).
 *
 * Two kinds of key, one table:
 *  - a stored file, by student, file name, size, modification time and
 *    inode ("f 3 alice.msl.~7~ 1234 1700000000.123456789 98765"): a page
 *    listing a student's versions reads and hashes only files it has not
 *    seen as they are now, so /me costs the same with 5 versions or 5,000;
 *  - bytes judged for a student, by student and SHA-256
 *    ("s 3 e3b0c442..."): never shared between students, so an upload of
 *    bytes another student sent is judged as slowly as any new bytes, and
 *    the time of an answer says nothing about anyone else's entry.
 * When full, the least recently used verdict goes (not the whole table). A
 * hash table of chains finds a key; a doubly linked list keeps the order
 * of use. The caller holds the server's lock. */
#include "server_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static unsigned key_hash(const char *key)
{
    unsigned h = 2166136261u;           /* FNV-1a */
    for (const unsigned char *p = (const unsigned char *)key; *p; p++)
        h = (h ^ *p) * 16777619u;
    return h;
}

int tow_vcache_init(tow_vcache *c, int capacity)
{
    memset(c, 0, sizeof *c);
    if (capacity < 1)
        capacity = 1;
    c->slots = calloc((size_t)capacity, sizeof *c->slots);
    c->buckets = malloc((size_t)capacity * sizeof *c->buckets);
    if (!c->slots || !c->buckets) {
        tow_vcache_free(c);
        return -1;
    }
    for (int i = 0; i < capacity; i++)
        c->buckets[i] = -1;
    c->capacity = capacity;
    c->head = c->tail = -1;
    return 0;
}

void tow_vcache_free(tow_vcache *c)
{
    free(c->slots);
    free(c->buckets);
    memset(c, 0, sizeof *c);
}

static void unlink_use(tow_vcache *c, int i)
{
    tow_vcache_slot *x = &c->slots[i];
    if (x->prev >= 0)
        c->slots[x->prev].next = x->next;
    else
        c->head = x->next;
    if (x->next >= 0)
        c->slots[x->next].prev = x->prev;
    else
        c->tail = x->prev;
}

static void push_front(tow_vcache *c, int i)
{
    tow_vcache_slot *x = &c->slots[i];
    x->prev = -1;
    x->next = c->head;
    if (c->head >= 0)
        c->slots[c->head].prev = i;
    c->head = i;
    if (c->tail < 0)
        c->tail = i;
}

static int find(const tow_vcache *c, const char *key)
{
    for (int i = c->buckets[key_hash(key) % (unsigned)c->capacity]; i >= 0;
         i = c->slots[i].chain)
        if (!strcmp(c->slots[i].key, key))
            return i;
    return -1;
}

int tow_vcache_get(tow_vcache *c, const char *key, int want_pull, tow_verdict *out)
{
    int i = c->capacity ? find(c, key) : -1;
    const tow_verdict *v = i >= 0 ? &c->slots[i].verdict : NULL;
    if (!v || (want_pull && v->valid && !v->has_pull)) {
        c->misses++;
        return 0;
    }
    *out = *v;
    unlink_use(c, i);
    push_front(c, i);       /* used now */
    c->hits++;
    return 1;
}

void tow_vcache_put(tow_vcache *c, const char *key, const tow_verdict *v)
{
    if (!c->capacity || strlen(key) >= sizeof c->slots[0].key)
        return;             /* a key that does not fit is not cached (never cut: two would meet) */
    int i = find(c, key);
    if (i >= 0) {
        unlink_use(c, i);
    } else {
        if (c->used < c->capacity) {
            i = c->used++;
        } else {
            /* Full: the least recently used goes, out of its chain too. */
            i = c->tail;
            unlink_use(c, i);
            int *p = &c->buckets[key_hash(c->slots[i].key) % (unsigned)c->capacity];
            while (*p != i)
                p = &c->slots[*p].chain;
            *p = c->slots[i].chain;
            c->evictions++;
        }
        snprintf(c->slots[i].key, sizeof c->slots[i].key, "%s", key);
        int *b = &c->buckets[key_hash(key) % (unsigned)c->capacity];
        c->slots[i].chain = *b;
        *b = i;
    }
    c->slots[i].verdict = *v;
    push_front(c, i);
}

int tow_vcache_key_bytes(char *buf, size_t size, int student, const char *sha256)
{
    int n = snprintf(buf, size, "s %d %s", student, sha256);
    return n >= 0 && (size_t)n < size ? 0 : -1;
}

int tow_vcache_key_file(char *buf, size_t size, int student, const tow_store_version *v)
{
    int n = snprintf(buf, size, "f %d %s %ld %lld.%09ld %lu", student, v->file, v->bytes,
                     (long long)v->stored, v->stored_ns, v->inode);
    return n >= 0 && (size_t)n < size ? 0 : -1;
}
