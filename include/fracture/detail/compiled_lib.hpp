#pragma once
// Header-only by default. With FRACTURE_COMPILED_LIB defined (linking fracture::compiled defines
// it), the double-precision pipeline is compiled once, in that library, instead of in every file
// that includes it (as spdlog's SPDLOG_COMPILED_LIB does):
//  - function templates: the FRACTURE_EXTERN_TEMPLATE_<UNIT> lines at the end of their headers are
//    explicit instantiation declarations for double ("extern template", [temp.explicit]/11) in a
//    user's file, and definitions in the library file that compiles that unit
//    (src/compiled_<unit>.cpp defines FRACTURE_COMPILING_<UNIT>);
//  - FractureSystem (not a template): its member definitions are left out of users' files.
// Other scalars (float) are still instantiated from the headers where they are used.

#if defined(FRACTURE_COMPILED_LIB)
#define FRACTURE_INSTANTIATE_DOUBLE 1
#else
#define FRACTURE_INSTANTIATE_DOUBLE 0  // header-only: the FRACTURE_EXTERN_TEMPLATE_* lines are skipped
#endif

#if defined(FRACTURE_COMPILING_MESH)
#define FRACTURE_EXTERN_TEMPLATE_MESH template
#else
#define FRACTURE_EXTERN_TEMPLATE_MESH extern template
#endif
#if defined(FRACTURE_COMPILING_OPENVDB)
#define FRACTURE_EXTERN_TEMPLATE_OPENVDB template
#else
#define FRACTURE_EXTERN_TEMPLATE_OPENVDB extern template
#endif
#if defined(FRACTURE_COMPILING_FEM)
#define FRACTURE_EXTERN_TEMPLATE_FEM template
#else
#define FRACTURE_EXTERN_TEMPLATE_FEM extern template
#endif
#if defined(FRACTURE_COMPILING_FRACTURE)
#define FRACTURE_EXTERN_TEMPLATE_FRACTURE template
#else
#define FRACTURE_EXTERN_TEMPLATE_FRACTURE extern template
#endif

// FractureSystem's member definitions: inline in every user's file (header-only), or out of line
// in the library's src/compiled_system.cpp only.
#if !defined(FRACTURE_COMPILED_LIB)
#define FRACTURE_SYSTEM_DEFINITIONS 1
#define FRACTURE_INLINE inline
#elif defined(FRACTURE_COMPILING_SYSTEM)
#define FRACTURE_SYSTEM_DEFINITIONS 1
#define FRACTURE_INLINE
#else
#define FRACTURE_SYSTEM_DEFINITIONS 0
#define FRACTURE_INLINE
#endif
