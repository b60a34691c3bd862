/* ABI 1's layout, from the frozen header. */
#include "plugin_v1.h"
#include "layout_fields.h"

extern const abi_entry abi_layout_v1[];
ABI_TABLE(abi_layout_v1);
