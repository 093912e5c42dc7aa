/// @file
/// @brief Header-only by default, or compiled once: VPC_INLINE and VPC_COMPILED.
///
/// vpc is header-only: including a header gives every definition, and a program needs no vpc
/// library. The heavy classes (the controller, the problem, the solver, ...) keep their
/// definitions in a `.hxx` file next to their header, which the header includes. A program that
/// includes them in many translation units pays GCC's optimiser for the same code in each (tens of
/// seconds per unit). Defining VPC_COMPILED (in every translation unit of the program, e.g. with
/// target_compile_definitions) stops the headers from including their `.hxx`; the program then
/// compiles them once, in one translation unit that includes <vpc/compiled.ipp>, or links
/// vpc::compiled, the CMake library of the project that does so (docs/install.md).
#pragma once

#if defined(VPC_COMPILED)
#define VPC_INLINE
#else
#define VPC_INLINE inline
#endif
