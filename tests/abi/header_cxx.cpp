// plugin.h and plugin.hpp must compile as C++ with -Werror.
#include "atoll/plugin.h"
#include "atoll/plugin.hpp"

int atoll_header_cxx_check() { return static_cast<int>(atl::desc<atoll_pass_desc>().struct_size); }
