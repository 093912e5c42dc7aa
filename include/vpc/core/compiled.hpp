/// @file
/// @brief Header-only by default, or compiled once: VPC_INLINE and VPC_COMPILED.
///
/// vpc is header-only: including a header gives every definition, and a program needs no vpc
/// library. Each header keeps its declarations and short inline functions; its longer
/// definitions are in the `.hxx` file of the same name, which the header includes at its end.
/// A program that includes vpc in many translation units pays GCC for those definitions in each
/// (25-30 s for <vpc/vpc.hpp>, mostly template instantiation). Defining VPC_COMPILED (in every
/// translation unit of the program, e.g. with target_compile_definitions) stops the headers
/// before their `.hxx`; the program then compiles the definitions once, in one translation unit
/// that includes <vpc/compiled.hxx>. A project that adds vpc with add_subdirectory() links
/// vpc::compiled instead, which does both (docs/your-robot.md, "Installing").
#pragma once

#if defined(VPC_COMPILED)
#define VPC_INLINE
#else
#define VPC_INLINE inline
#endif
