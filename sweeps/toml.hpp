#pragma once
// toml++, as every part of ctrlsweep includes it. Its internal assertions check parser
// preconditions that a malformed spec can violate (toml++ 3.3 aborts in parse_key on a
// table header such as "[{sweep]"); with NDEBUG they are compiled out and the branch
// after them reports a parse error. Every build type here behaves like that release
// build, so a hostile spec is a spec error (exit 2), never an abort.

#ifndef TOML_ASSERT
#define TOML_ASSERT(expr) static_cast<void>(0)
#endif
#include <toml++/toml.h>
