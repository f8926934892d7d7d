/* SPDX-License-Identifier: BSD-3-Clause */
/* fuzz_cli.c - libFuzzer harness: the pst CLI end to end, in-process. The
 * input's first byte picks a command line, the rest is written as the file it
 * reads (params, implant, laxity or pst-measured); pst_main.c's main runs with
 * stdout sent to a file.
 * Properties (abort = finding): no crash or sanitizer report; the exit status
 * is 0, 1 (data) or 2 (usage); a failing command writes nothing to stdout (the
 * CLI computes its result before it prints); an error exit prints "pst: " on
 * stderr; `pst params --params F` and `pst implant --implant F` that accept F
 * print a file that they accept again and print identically (round trip).
 * Commands: params, implant, laxity, curve, recruit, predict --set 1 and 5,
 * calibrate (text and params formats), envelope (the file as params or as
 * implant), whatif. Not diagnose: its full fits take seconds per input
 * (fuzz_diagnose drives pst_diagnose in a cheap mode).
 * Seeds: tests/fuzz/corpus/cli/ (tests/fuzz/make_seeds.py). */
#include <fcntl.h>
#include <unistd.h>

#define main pst_cli_main
#include "../../port/cli/pst_main.c"
#undef main

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define FILE_ARG "@"
static const char *const commands[][8] = {
    {"params", "--params", FILE_ARG, NULL},
    {"implant", "--implant", FILE_ARG, NULL},
    {"laxity", "--params", FILE_ARG, "--format", "json", NULL},
    {"curve", "--dof", "er", "--flexion", "45", "--torques", "1:5:2", NULL},
    {"recruit", "--dof", "ir", "--flexion", "90", "--torque", "5", NULL},
    {"predict", "--set", "1", "--laxity", FILE_ARG, NULL},
    {"predict", "--set", "5", "--laxity", FILE_ARG, "--format", "json", NULL},
    {"calibrate", "--measured", FILE_ARG, NULL},
    {"calibrate", "--measured", FILE_ARG, "--format", "params", NULL},
    {"envelope", "--params", FILE_ARG, NULL},
    {"envelope", "--implant", FILE_ARG, "--format", "json", NULL},
    {"whatif", "--implant", FILE_ARG, NULL},
};
#define N_COMMANDS (sizeof commands / sizeof commands[0])

static char in_path[64], out_path[64], err_path[64], again_path[64];
static int saved_fd[3] = {-1, -1, -1};

/* fd 1 or 2 to path (created, truncated); restore_fd puts the original back. */
static void redirect_fd(int fd, const char *path)
{
    int f = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (f < 0 || dup2(f, fd) < 0) abort();
    close(f);
}

static void restore_fd(int fd)
{
    if (dup2(saved_fd[fd], fd) < 0) abort();
}

static long file_size(const char *path)
{
    FILE *f = fopen(path, "rb");
    long n;
    if (f == NULL) return -1;
    n = fseek(f, 0, SEEK_END) == 0 ? ftell(f) : -1;
    fclose(f);
    return n;
}

static int write_file(const char *path, const uint8_t *data, size_t size)
{
    FILE *f = fopen(path, "wb");
    int ok;
    if (f == NULL) return -1;
    ok = fwrite(data, 1, size, f) == size;
    return fclose(f) == 0 && ok ? 0 : -1;
}

static char *read_all(const char *path, long *n)
{
    FILE *f = fopen(path, "rb");
    char *b;
    *n = file_size(path);
    if (f == NULL || *n < 0) abort();
    b = malloc((size_t)*n + 1);
    if (b == NULL || fread(b, 1, (size_t)*n, f) != (size_t)*n) abort();
    fclose(f);
    return b;
}

/* Run command c with FILE_ARG = file; stdout to out, stderr to err_path. */
static int run(unsigned c, const char *file, const char *out)
{
    char *argv[10];
    int argc = 1, rc;
    argv[0] = (char *)"pst";
    while (commands[c][argc - 1] != NULL) {
        const char *a = commands[c][argc - 1];
        argv[argc] = (char *)(strcmp(a, FILE_ARG) == 0 ? file : a);
        argc++;
    }
    argv[argc] = NULL;
    fflush(stdout);
    fflush(stderr);
    redirect_fd(1, out);
    redirect_fd(2, err_path);
    clearerr(stdout);
    errno = 0;
    rc = pst_cli_main(argc, argv);
    fflush(stdout);
    fflush(stderr);
    restore_fd(1);
    restore_fd(2);
    clearerr(stdout);
    return rc;
}

static void check_run(int rc)
{
    if (rc != CLI_EXIT_OK && rc != CLI_EXIT_DATA && rc != CLI_EXIT_USAGE) abort();
    if (rc != CLI_EXIT_OK) {
        long n;
        char *e = read_all(err_path, &n);
        if (file_size(out_path) != 0) abort(); /* partial result */
        if (n < 5 || memcmp(e, "pst: ", 5) != 0) abort();
        free(e);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    unsigned c;
    int rc;
    if (in_path[0] == '\0') {
        long pid = (long)getpid();
        snprintf(in_path, sizeof in_path, "/tmp/pst-fuzz-cli-%ld.in", pid);
        snprintf(out_path, sizeof out_path, "/tmp/pst-fuzz-cli-%ld.out", pid);
        snprintf(err_path, sizeof err_path, "/tmp/pst-fuzz-cli-%ld.err", pid);
        snprintf(again_path, sizeof again_path, "/tmp/pst-fuzz-cli-%ld.again", pid);
        saved_fd[1] = dup(1);
        saved_fd[2] = dup(2);
        if (saved_fd[1] < 0 || saved_fd[2] < 0) abort();
    }
    if (size < 1) return 0;
    c = data[0] % N_COMMANDS;
    if (write_file(in_path, data + 1, size - 1) != 0) abort();
    rc = run(c, in_path, out_path);
    check_run(rc);
    if (rc == CLI_EXIT_OK && c <= 1) { /* params / implant: the printed file round-trips */
        long n1, n2;
        char *first = read_all(out_path, &n1), *second;
        if (run(c, out_path, again_path) != CLI_EXIT_OK) abort();
        second = read_all(again_path, &n2);
        if (n1 != n2 || memcmp(first, second, (size_t)n1) != 0) abort();
        free(first);
        free(second);
    }
    return 0;
}
