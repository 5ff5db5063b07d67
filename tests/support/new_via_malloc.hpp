#pragma once
// The global operator new and delete of a test executable that watches its allocations, replaced
// by std::malloc and std::free (tests/support/new_via_malloc.cpp, linked into such an executable
// alone: CMakeLists.txt). Every allocation then reaches malloc, which a test may replace as well
// (test_solver_memory.cpp), and the calls of operator new can be counted while armed
// (test_cgmres_no_malloc.cpp). The nothrow forms are replaced too, so that every new pairs with
// this free() (with only the throwing forms replaced, AddressSanitizer reports
// std::get_temporary_buffer's nothrow new freed by this delete as an alloc-dealloc mismatch).
namespace hexmpc::test {

/// While true, operator_new_calls counts every call of a global operator new.
extern bool count_operator_new;
extern int operator_new_calls;

}  // namespace hexmpc::test
