/* Today's layout of the same fields, from sdk/include/atoll/plugin.h, and what it added. */
#include "atoll/plugin.h"
#include "layout_fields.h"

extern const abi_entry abi_layout_current[];
ABI_TABLE(abi_layout_current);
extern const abi_entry abi_added_current[];
ABI_ADDED_TABLE(abi_added_current);
extern const abi_struct abi_structs_current[];
ABI_STRUCT_TABLE(abi_structs_current);
