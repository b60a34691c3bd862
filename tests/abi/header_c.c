/* plugin.h must compile as strict C99 (built with -std=c99 -pedantic -Werror). */
#include "atoll/plugin.h"

int atoll_header_c_check(void);
int atoll_header_c_check(void) {
    atoll_pass_desc d = {0};
    d.struct_size = sizeof d;
    return (int)d.struct_size;
}
