#pragma once
#include "copvk/engine/context.h"

namespace copvk::test {
// One device for the whole test process, with the Khronos validation layer on. A listener in
// test_main.cpp fails the run when the layer says anything.
Context& context();
bool context_created();
}  // namespace copvk::test
