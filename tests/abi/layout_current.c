/* Today's layout of the same fields, from sdk/include/atoll/plugin.h. */
#include "atoll/plugin.h"
#include "layout_fields.h"

extern const abi_entry abi_layout_current[];
ABI_TABLE(abi_layout_current);
