/* file.c - bounded reads of regular files, SHA-256 (tow_util.h). */
#include "tow_util.h"

#include <errno.h>
#include <fcntl.h>
#include <nettle/sha2.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static const char *kind_of(mode_t m)
{
    if (S_ISDIR(m)) return "is a folder, not a file";
    if (S_ISFIFO(m)) return "is a FIFO (named pipe), not a file";
    if (S_ISSOCK(m)) return "is a socket, not a file";
    if (S_ISCHR(m) || S_ISBLK(m)) return "is a device, not a file";
    return "is not a regular file";
}

int tow_read_file(const char *path, long max_bytes, char **text, long *length, char *err,
                  size_t err_size)
{
    *text = NULL;
    *length = 0;
    /* O_NONBLOCK: opening a FIFO for reading would otherwise wait for a
     * writer forever; the type is then checked before any read. */
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    if (fd < 0) {
        snprintf(err, err_size, "cannot open: %s", strerror(errno));
        return -1;
    }
    struct stat st;
    if (fstat(fd, &st) != 0) {
        snprintf(err, err_size, "cannot read: %s", strerror(errno));
        close(fd);
        return -1;
    }
    if (!S_ISREG(st.st_mode)) {
        snprintf(err, err_size, "%s", kind_of(st.st_mode));
        close(fd);
        return -1;
    }
    if (st.st_size > max_bytes) {
        snprintf(err, err_size, "is %lld bytes, larger than the limit of %ld bytes",
                 (long long)st.st_size, max_bytes);
        close(fd);
        return -1;
    }
    /* The size can change while reading: read at most max_bytes + 1 and
     * refuse if the last byte arrives. */
    size_t cap = (size_t)st.st_size + 1, used = 0;
    char *buf = malloc(cap + 1);
    if (!buf) {
        snprintf(err, err_size, "out of memory");
        close(fd);
        return -1;
    }
    for (;;) {
        if (used == cap) {
            if ((long)cap > max_bytes)
                break;
            size_t ncap = cap * 2 > (size_t)max_bytes + 1 ? (size_t)max_bytes + 1 : cap * 2;
            char *p = realloc(buf, ncap + 1);
            if (!p) {
                snprintf(err, err_size, "out of memory");
                free(buf);
                close(fd);
                return -1;
            }
            buf = p;
            cap = ncap;
        }
        ssize_t r = read(fd, buf + used, cap - used);
        if (r < 0 && errno == EINTR)
            continue;
        if (r < 0) {
            snprintf(err, err_size, "cannot read: %s", strerror(errno));
            free(buf);
            close(fd);
            return -1;
        }
        if (r == 0)
            break;
        used += (size_t)r;
    }
    close(fd);
    if ((long)used > max_bytes) {
        snprintf(err, err_size, "is larger than the limit of %ld bytes", max_bytes);
        free(buf);
        return -1;
    }
    buf[used] = '\0';
    *text = buf;
    *length = (long)used;
    return 0;
}

void tow_sha256_hex(const void *data, size_t len, char hex[TOW_SHA256_HEX_SIZE])
{
    struct sha256_ctx ctx;
    uint8_t digest[SHA256_DIGEST_SIZE];
    sha256_init(&ctx);
    sha256_update(&ctx, len, (const uint8_t *)data);
    sha256_digest(&ctx, SHA256_DIGEST_SIZE, digest);
    static const char digits[] = "0123456789abcdef";
    for (int i = 0; i < SHA256_DIGEST_SIZE; i++) {
        hex[2 * i] = digits[digest[i] >> 4];
        hex[2 * i + 1] = digits[digest[i] & 15];
    }
    hex[2 * SHA256_DIGEST_SIZE] = '\0';
}

int tow_sha256_file(const char *path, long max_bytes, char hex[TOW_SHA256_HEX_SIZE])
{
    char *text, err[256];
    long len;
    if (tow_read_file(path, max_bytes, &text, &len, err, sizeof err) != 0)
        return -1;
    tow_sha256_hex(text, (size_t)len, hex);
    free(text);
    return 0;
}

const char *tow_path_file_name(const char *path, size_t *len)
{
    if (!path)
        return NULL;
    const char *end = path + strlen(path);
    while (end > path + 1 && end[-1] == '/')
        end--;
    const char *start = end;
    while (start > path && start[-1] != '/')
        start--;
    if (len)
        *len = (size_t)(end - start);
    return start;
}
