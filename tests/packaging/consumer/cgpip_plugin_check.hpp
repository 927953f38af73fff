#pragma once
// The installed plugin ABI header is on the include path too, and is plain C.
#include <plugin_abi.h>

static_assert(CGPIP_PLUGIN_ABI_VERSION >= 2, "the installed plugin_abi.h is older than version 2");
