/* SPDX-License-Identifier: BSD-3-Clause */
/* fi_shim.c - LD_PRELOAD fault injection for the host programs (glibc).
 *
 * Every call of the allocation and stdio functions below that a program makes
 * after start-up is a failure point, numbered from 1 in call order. With
 * FI_FAIL=N the Nth one fails, as the real failure would:
 *   malloc, calloc, realloc        NULL, errno ENOMEM (that call only)
 *   fopen, tmpfile                 NULL, errno EIO (that call only)
 *   getc, fgetc, fgets, fread,     the stream's descriptor is replaced by one
 *   getline, getdelim              whose reads fail (EISDIR) and the call goes
 *                                  on: the error surfaces when the stream next
 *                                  refills (for a file already buffered, at its
 *                                  end: an error where EOF was expected)
 *   fwrite, fputs, fputc, putc,    the descriptor is replaced by /dev/full
 *   putchar, puts, printf,         (ENOSPC) and the call goes on: the error
 *   fprintf, vprintf, vfprintf,    surfaces at the next flush, as a full disk
 *   fflush, fclose                 does
 *   fclose of a read stream        closed, then EOF with errno EIO
 * Writes to stderr are not failure points (the error message must get out).
 * getc / fgetc count once per line (the first call on a stream and each
 * call after a '\n'), not per byte.
 * FI_LOG=path: "points N" (the number of failure points the run reached) is
 * written there at exit, and "failed N FUNCTION fd F" when the failure is
 * injected. Without FI_FAIL the run is unchanged (counting only).
 * Built by tests/faultinject/run.sh (make faultinject); host-only test code,
 * not part of the library. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdio_ext.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <unistd.h>

extern void *__libc_malloc(size_t);
extern void *__libc_calloc(size_t, size_t);
extern void *__libc_realloc(void *, size_t);

static unsigned long points, fail_at;
static int armed, log_fd = -1;
static FILE *line_stream; /* getc: the stream whose next call starts a line */
static int line_start = 1;

static FILE *(*real_fopen)(const char *, const char *);
static FILE *(*real_tmpfile)(void);
static int (*real_fclose)(FILE *);
static int (*real_fflush)(FILE *);
static int (*real_getc)(FILE *);
static int (*real_fgetc)(FILE *);
static char *(*real_fgets)(char *, int, FILE *);
static size_t (*real_fread)(void *, size_t, size_t, FILE *);
static ssize_t (*real_getdelim)(char **, size_t *, int, FILE *);
static ssize_t (*real_getline)(char **, size_t *, FILE *);
static size_t (*real_fwrite)(const void *, size_t, size_t, FILE *);
static int (*real_fputs)(const char *, FILE *);
static int (*real_fputc)(int, FILE *);
static int (*real_putc)(int, FILE *);
static int (*real_puts)(const char *);
static int (*real_vfprintf)(FILE *, const char *, va_list);

static void put_text(const char *s)
{
    if (log_fd >= 0 && write(log_fd, s, strlen(s)) < 0) log_fd = -1;
}

static void put_number(unsigned long v)
{
    char b[24];
    int i = (int)sizeof b - 1;
    b[i] = '\0';
    do {
        b[--i] = (char)('0' + v % 10);
        v /= 10;
    } while (v > 0 && i > 0);
    put_text(b + i);
}

#define RESOLVE(name) real_##name = (__typeof__(real_##name))dlsym(RTLD_NEXT, #name)

__attribute__((constructor)) static void fi_init(void)
{
    const char *f = getenv("FI_FAIL"), *log = getenv("FI_LOG");
    RESOLVE(fopen);
    RESOLVE(tmpfile);
    RESOLVE(fclose);
    RESOLVE(fflush);
    RESOLVE(getc);
    RESOLVE(fgetc);
    RESOLVE(fgets);
    RESOLVE(fread);
    RESOLVE(getdelim);
    RESOLVE(getline);
    RESOLVE(fwrite);
    RESOLVE(fputs);
    RESOLVE(fputc);
    RESOLVE(putc);
    RESOLVE(puts);
    RESOLVE(vfprintf);
    fail_at = f != NULL ? strtoul(f, NULL, 10) : 0;
    if (log != NULL) log_fd = open(log, O_WRONLY | O_CREAT | O_TRUNC | O_APPEND, 0600);
    armed = 1;
}

__attribute__((destructor)) static void fi_fini(void)
{
    armed = 0;
    put_text("points ");
    put_number(points);
    put_text("\n");
}

/* 1 when this call is the one to fail. */
static int point(const char *name, int fd)
{
    if (!armed) return 0;
    if (++points != fail_at) return 0;
    put_text("failed ");
    put_number(points);
    put_text(" ");
    put_text(name);
    put_text(" fd ");
    put_number(fd < 0 ? 9999ul : (unsigned long)fd);
    put_text("\n");
    return 1;
}

/* From now on the stream's descriptor fails: reads with EISDIR, writes with ENOSPC. */
static void break_stream(FILE *f, int for_write)
{
    int fd = fileno(f), bad;
    if (fd < 0) return;
    bad = for_write ? open("/dev/full", O_WRONLY) : open("/", O_RDONLY | O_DIRECTORY);
    if (bad < 0) return;
    (void)dup2(bad, fd);
    close(bad);
}

static int is_stderr(FILE *f)
{
    return f == stderr || (f != NULL && fileno(f) == 2);
}

static int write_point(const char *name, FILE *f)
{
    if (is_stderr(f)) return 0;
    if (point(name, fileno(f))) break_stream(f, 1);
    return 0;
}

static void read_point(const char *name, FILE *f)
{
    if (point(name, fileno(f))) break_stream(f, 0);
}

void *malloc(size_t n)
{
    if (point("malloc", -1)) {
        errno = ENOMEM;
        return NULL;
    }
    return __libc_malloc(n);
}

void *calloc(size_t n, size_t size)
{
    if (point("calloc", -1)) {
        errno = ENOMEM;
        return NULL;
    }
    return __libc_calloc(n, size);
}

void *realloc(void *p, size_t n)
{
    if (point("realloc", -1)) {
        errno = ENOMEM;
        return NULL;
    }
    return __libc_realloc(p, n);
}

FILE *fopen(const char *path, const char *mode)
{
    if (point("fopen", -1)) {
        errno = EIO;
        return NULL;
    }
    return real_fopen(path, mode);
}

FILE *tmpfile(void)
{
    if (point("tmpfile", -1)) {
        errno = EIO;
        return NULL;
    }
    return real_tmpfile();
}

int fclose(FILE *f)
{
    if (!is_stderr(f) && point("fclose", fileno(f))) {
        if (__fwritable(f)) {
            break_stream(f, 1);
        } else {
            (void)real_fclose(f);
            errno = EIO;
            return EOF;
        }
    }
    if (f == line_stream) line_stream = NULL;
    return real_fclose(f);
}

int fflush(FILE *f)
{
    if (f != NULL) write_point("fflush", f);
    else (void)point("fflush", -1);
    return real_fflush(f);
}

static int line_char(const char *name, FILE *f, int c)
{
    line_start = c == '\n' || c == EOF;
    line_stream = f;
    (void)name;
    return c;
}

int getc(FILE *f)
{
    if (f != line_stream || line_start) read_point("getc", f);
    return line_char("getc", f, real_getc(f));
}

int fgetc(FILE *f)
{
    if (f != line_stream || line_start) read_point("fgetc", f);
    return line_char("fgetc", f, real_fgetc(f));
}

char *fgets(char *s, int n, FILE *f)
{
    read_point("fgets", f);
    return real_fgets(s, n, f);
}

size_t fread(void *p, size_t size, size_t n, FILE *f)
{
    read_point("fread", f);
    return real_fread(p, size, n, f);
}

ssize_t getdelim(char **line, size_t *n, int delim, FILE *f)
{
    read_point("getdelim", f);
    return real_getdelim(line, n, delim, f);
}

ssize_t getline(char **line, size_t *n, FILE *f)
{
    read_point("getline", f);
    return real_getline(line, n, f);
}

size_t fwrite(const void *p, size_t size, size_t n, FILE *f)
{
    write_point("fwrite", f);
    return real_fwrite(p, size, n, f);
}

int fputs(const char *s, FILE *f)
{
    write_point("fputs", f);
    return real_fputs(s, f);
}

int fputc(int c, FILE *f)
{
    write_point("fputc", f);
    return real_fputc(c, f);
}

int putc(int c, FILE *f)
{
    write_point("putc", f);
    return real_putc(c, f);
}

int putchar(int c)
{
    write_point("putchar", stdout);
    return real_putc(c, stdout);
}

int puts(const char *s)
{
    write_point("puts", stdout);
    return real_puts(s);
}

int vfprintf(FILE *f, const char *fmt, va_list ap)
{
    write_point("vfprintf", f);
    return real_vfprintf(f, fmt, ap);
}

int vprintf(const char *fmt, va_list ap)
{
    write_point("vprintf", stdout);
    return real_vfprintf(stdout, fmt, ap);
}

int fprintf(FILE *f, const char *fmt, ...)
{
    va_list ap;
    int n;
    write_point("fprintf", f);
    va_start(ap, fmt);
    n = real_vfprintf(f, fmt, ap);
    va_end(ap);
    return n;
}

int printf(const char *fmt, ...)
{
    va_list ap;
    int n;
    write_point("printf", stdout);
    va_start(ap, fmt);
    n = real_vfprintf(stdout, fmt, ap);
    va_end(ap);
    return n;
}
