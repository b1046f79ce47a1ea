/* read_file: the whole file at `path` as a NUL-terminated string (malloc; free it), or NULL.
 * Shared by the C examples and tests of ffi/. */
#ifndef PAMKIT_READ_FILE_H
#define PAMKIT_READ_FILE_H

#include <stdio.h>
#include <stdlib.h>

static char *read_file(const char *path)
{
    FILE *f = fopen(path, "rb");
    char *text;
    long n;
    if (f == NULL || fseek(f, 0, SEEK_END) != 0 || (n = ftell(f)) < 0 ||
        fseek(f, 0, SEEK_SET) != 0) {
        if (f != NULL) {
            fclose(f);
        }
        return NULL;
    }
    text = malloc((size_t)n + 1);
    if (text != NULL && fread(text, 1, (size_t)n, f) != (size_t)n) {
        free(text);
        text = NULL;
    }
    if (text != NULL) {
        text[n] = '\0';
    }
    fclose(f);
    return text;
}

#endif /* PAMKIT_READ_FILE_H */
