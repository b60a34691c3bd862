/* A library whose only content is a constructor that writes the file named by
 * ATOLL_TEST_MARKER: that the file exists proves the library was loaded and ran code. The
 * security tests name it from scene files and command lines in every way an id could escape
 * the plugin folders, and check that the marker never appears. */
#include <stdio.h>
#include <stdlib.h>

__attribute__((constructor)) static void leave_marker(void) {
    const char *path = getenv("ATOLL_TEST_MARKER");
    FILE *file = path ? fopen(path, "w") : NULL;
    if (!file) return;
    fputs("a constructor ran\n", file);
    fclose(file);
}
