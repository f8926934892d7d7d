/* SPDX-License-Identifier: BSD-3-Clause */
/* replay_main.c - plain driver for the libFuzzer harnesses (gcc or clang, no
 * libFuzzer): feeds every file of the corpus directory FUZZ_CORPUS (or of the
 * directories given as arguments) to LLVMFuzzerTestOneInput once, plus the
 * empty input. A finding aborts; otherwise it prints the test summary line
 * "fuzz_replay_NAME: N passed, 0 failed" (N = inputs replayed).
 * The harness's own messages (parser errors) go to /dev/null unless
 * FUZZ_VERBOSE is set; a crash still shows as a missing summary line. */
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define MAX_INPUT (1u << 20)

static int replay_file(const char *path, unsigned char *buf)
{
    FILE *f = fopen(path, "rb");
    size_t n;
    if (f == NULL) return -1;
    n = fread(buf, 1, MAX_INPUT, f);
    fclose(f);
    (void)LLVMFuzzerTestOneInput(buf, n);
    return 0;
}

static int replay_dir(const char *dir, unsigned char *buf, unsigned long *count)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    char path[4096];
    if (d == NULL) {
        printf("replay: cannot open corpus %s\n", dir);
        return -1;
    }
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.') continue;
        if ((size_t)snprintf(path, sizeof path, "%s/%s", dir, e->d_name) >= sizeof path) continue;
        if (replay_file(path, buf) == 0) (*count)++;
    }
    closedir(d);
    return 0;
}

int main(int argc, char **argv)
{
    static unsigned char buf[MAX_INPUT];
    unsigned long count = 0;
    int bad = 0;
    if (getenv("FUZZ_VERBOSE") == NULL && freopen("/dev/null", "w", stderr) == NULL) return 1;
    (void)LLVMFuzzerTestOneInput(buf, 0);
    count++;
    if (argc > 1) {
        int i;
        for (i = 1; i < argc; i++) bad |= replay_dir(argv[i], buf, &count) != 0;
    } else {
        bad |= replay_dir(FUZZ_CORPUS, buf, &count) != 0;
    }
    printf("fuzz_replay_%s: %lu passed, %d failed\n", FUZZ_NAME, count, bad);
    return bad;
}
