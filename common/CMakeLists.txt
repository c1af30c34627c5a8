# The shipped shaders, embedded in the binaries.
file(GLOB REYES_SHIPPED_SHADERS ${PROJECT_SOURCE_DIR}/shaders/*.sl)
set(REYES_EMBEDDED_SHADERS ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp)
add_custom_command(
  OUTPUT ${REYES_EMBEDDED_SHADERS}
  COMMAND ${CMAKE_COMMAND} -DOUT=${REYES_EMBEDDED_SHADERS} -DDIR=${PROJECT_SOURCE_DIR}/shaders
          -P ${CMAKE_CURRENT_SOURCE_DIR}/shading/embed_shaders.cmake
  DEPENDS ${REYES_SHIPPED_SHADERS} ${CMAKE_CURRENT_SOURCE_DIR}/shading/embed_shaders.cmake
  COMMENT "Embedding shaders/*.sl")

# The shading-language compiler's identity (sl/compiler_id.cmake), for the compiled-shader
# cache on disk.
file(GLOB REYES_SL_COMPILER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/sl/*.h ${CMAKE_CURRENT_SOURCE_DIR}/sl/*.cpp)
set(REYES_SL_COMPILER_ID ${CMAKE_CURRENT_BINARY_DIR}/generated/common/sl/compiler_id.h)
add_custom_command(
  OUTPUT ${REYES_SL_COMPILER_ID}
  COMMAND ${CMAKE_COMMAND} -DOUT=${REYES_SL_COMPILER_ID} -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/sl
          -P ${CMAKE_CURRENT_SOURCE_DIR}/sl/compiler_id.cmake
  DEPENDS ${REYES_SL_COMPILER_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/sl/compiler_id.cmake
  COMMENT "Hashing the shading-language compiler's sources")

# The renderer core: everything the `reyes` CLI, the farm's workers and the tests share.
add_library(reyes_core STATIC
  ${REYES_EMBEDDED_SHADERS}
  ${REYES_SL_COMPILER_ID}
  core/diagnostics.cpp
  core/heap_tuning.cpp
  core/search_path.cpp
  core/sha256.cpp
  rib/rib_request.cpp
  rib/gzip_inflater.cpp
  rib/rib_source.cpp
  rib/tokenizer.cpp
  rib/parser.cpp
  rib/params.cpp
  rib/scene_builder.cpp
  rib/builder_options.cpp
  rib/builder_transforms.cpp
  rib/builder_attributes.cpp
  rib/builder_geometry.cpp
  rib/builder_archives.cpp
  rib/builder_shaders.cpp
  rib/builder_textures.cpp
  rib/scene_folder.cpp
  rib/builder_motion.cpp
  rib/request_kinds.cpp
  rib/builder_nurbs.cpp
  rib/builder_curves.cpp
  rib/builder_subdiv.cpp
  rib/builder_points.cpp
  rib/builder_blobby.cpp
  rib/builder_solids.cpp
  rib/builder_detail.cpp rib/builder_builtin_geometry.cpp geometry/teapot.cpp
  rib/scene_loader.cpp
  scene/camera.cpp
  scene/solids.cpp
  scene/overrides.cpp
  geometry/shape.cpp
  geometry/quadric.cpp
  geometry/bilinear_patch.cpp
  geometry/bicubic_patch.cpp
  geometry/primvars.cpp
  geometry/triangulate.cpp
  geometry/polygon_mesh.cpp
  geometry/patch_mesh.cpp
  geometry/nurbs.cpp
  geometry/nurbs_surface.cpp
  geometry/nupatch.cpp
  geometry/curves.cpp
  geometry/curve_set.cpp
  geometry/trim.cpp
  geometry/item_batch.cpp
  geometry/points.cpp
  geometry/blobby_field.cpp
  geometry/blobby_mesh.cpp
  geometry/subdiv_topology.cpp
  geometry/subdiv_refiner.cpp
  geometry/subdiv_patch.cpp
  geometry/subdiv_basis.cpp
  geometry/subdiv_face.cpp
  geometry/subdiv_mesh.cpp
  sl/preprocess.cpp
  sl/source.cpp
  sl/lexer.cpp
  sl/parser.cpp
  sl/builtins.cpp
  sl/check.cpp
  sl/lower.cpp
  sl/uniformity.cpp
  sl/compile.cpp
  sl/program_io.cpp
  sl/compile_cache.cpp
  shading/vm.cpp
  shading/shadeops_registry.cpp
  shading/shadeops_math.cpp
  shading/shadeops_geometry.cpp
  shading/shadeops_color.cpp
  shading/shadeops_noise.cpp
  shading/shadeops_string.cpp
  shading/shadeops_lighting.cpp
  shading/shadeops_texture.cpp
  shading/shadeops_state.cpp
  shading/grid_lights.cpp
  shading/shader_instance.cpp
  shading/shader_library.cpp
  shading/grid_binding.cpp
  shading/vm_shaders.cpp
  shading/aov_capture.cpp
  shading/noise.cpp
  shading/color_space.cpp
  shading/spline.cpp
  shading/simd_math.cpp
  shading/light_kernels.cpp
  texture/texture_paths.cpp
  texture/texture_layer.cpp
  texture/texture_maker.cpp
  reyes/tess_decision.cpp
  reyes/dice.cpp
  reyes/edge_lattice.cpp
  reyes/stitch.cpp
  reyes/shade.cpp
  reyes/sample_buffer.cpp
  reyes/sample_quad.cpp
  reyes/claim_scan.cpp
  reyes/claim_values.cpp
  reyes/gaussian_weights.cpp
  reyes/sample_jitter.cpp
  reyes/solid_filter.cpp
  reyes/pixel_filter.cpp
  reyes/resolve.cpp
  reyes/deep_resolve.cpp
  reyes/frame_setup.cpp
  reyes/grid_cache.cpp
  reyes/bucket_layout.cpp
  reyes/split_cache.cpp
  reyes/frame_caches.cpp
  reyes/bucket_renderer.cpp
  reyes/frame_renderer.cpp
  image/frame_image.cpp
  image/display_encoder.cpp
  image/image_writer.cpp
  image/tiff_writer.cpp
  image/exr_writer.cpp
  image/image_compare.cpp
  image/tile_codec.cpp
  image/deep_pixels.cpp
  image/deep_writer.cpp
  bundle/manifest.cpp
  bundle/blob_store.cpp
  bundle/bundle_packer.cpp
)
target_include_directories(reyes_core PUBLIC ${PROJECT_SOURCE_DIR})
# The hider's edge tests must give bit-identical values for the two triangles sharing an
# edge: no contraction into fused multiply-adds there, whatever the target.
set_source_files_properties(reyes/sample_quad.cpp reyes/claim_scan.cpp reyes/claim_values.cpp
  reyes/gaussian_weights.cpp reyes/sample_jitter.cpp PROPERTIES
  COMPILE_OPTIONS -ffp-contract=off)
target_include_directories(reyes_core PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(reyes_core PUBLIC glm::glm spdlog::spdlog TBB::tbb PkgConfig::OIIO ZLIB::ZLIB OpenSSL::Crypto)
# libtiff writes plain TIFF displays (image/tiff_writer.h): 14 small libraries, where OpenImageIO's
# plugins map some 260 and 130 MB.
find_package(TIFF REQUIRED)
target_link_libraries(reyes_core PRIVATE TIFF::TIFF)
# OpenEXR's own library writes flat EXR displays (image/exr_writer.h), likewise without OIIO.
find_package(OpenEXR CONFIG REQUIRED)
target_link_libraries(reyes_core PRIVATE OpenEXR::OpenEXR)
# reyes_core calls OpenImageIO only through reyes_oiio.so, loaded on first use (image/oiio_module.h):
# PkgConfig::OIIO above gives its headers, and its library only to code that calls it directly
# (tests), since nothing else references it (--as-needed, top-level CMakeLists.txt).
target_link_libraries(reyes_core PUBLIC reyes_oiio_loader)
target_include_directories(reyes_core PUBLIC ${OSD_INCLUDE_DIR})
target_link_libraries(reyes_core PUBLIC ${OSD_CPU_LIB})
# Highway (Debian's libhwy-dev): the VM's vectorized pow/exp/log (shading/simd_math.cpp) and the
# hider's edge tests (reyes/claim_scan.cpp), compiled for several SIMD targets and picked at run
# time, so the binaries still run on any x86-64.
find_package(hwy CONFIG REQUIRED)
target_link_libraries(reyes_core PRIVATE hwy::hwy)
# The VM's per-point loops vectorize only if sqrt need not set errno (nothing reads it) and
# a select between two computed values may be made branch-free (FP operations do not trap;
# clang's default). Neither changes a result.
target_compile_options(reyes_core PRIVATE -fno-math-errno -fno-trapping-math)
target_compile_definitions(reyes_core PUBLIC GLM_FORCE_CXX17 REYES_VERSION="${PROJECT_VERSION}"
  REYES_SHADER_DIR="${PROJECT_SOURCE_DIR}/shaders")
# libmcpp (Debian's libmcpp-dev): the C preprocessor of the shading-language compiler.
# Its static library goes into reyes_core as one object with only the mcpp_* API global (its
# internals are globals named errors, line, infile, xmalloc...), and with its fopen/fclose renamed
# reyes_mcpp_fopen/fclose: after a fatal error mcpp leaves its include files open, and
# sl/preprocess.cpp closes them.
find_library(MCPP_LIB NAMES libmcpp.a REQUIRED)
find_path(MCPP_INCLUDE_DIR mcpp_lib.h REQUIRED)
set(MCPP_OBJECT ${CMAKE_CURRENT_BINARY_DIR}/mcpp_private.o)
set(MCPP_API mcpp_lib_main mcpp_use_mem_buffers mcpp_get_mem_buffer mcpp_reset_def_out_func
    mcpp_set_out_func)
list(TRANSFORM MCPP_API PREPEND --keep-global-symbol=)
add_custom_command(OUTPUT ${MCPP_OBJECT}
  COMMAND ${CMAKE_LINKER} -r -d --whole-archive ${MCPP_LIB} -o mcpp_all.o
  COMMAND ${CMAKE_OBJCOPY} --redefine-sym fopen=reyes_mcpp_fopen
          --redefine-sym fclose=reyes_mcpp_fclose ${MCPP_API} mcpp_all.o ${MCPP_OBJECT}
  DEPENDS ${MCPP_LIB} VERBATIM)
target_sources(reyes_core PRIVATE ${MCPP_OBJECT})
target_include_directories(reyes_core PRIVATE ${MCPP_INCLUDE_DIR})
