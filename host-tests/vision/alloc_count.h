// Counts global operator new calls in this test binary (alloc_count.cpp
// replaces the global allocation functions).
#pragma once
namespace hakobu::vtest {
long allocationCount();
}
