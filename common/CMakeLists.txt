# The renderer core: everything the `reyes` CLI, the farm's workers and the tests share.
add_library(reyes_core STATIC
  core/diagnostics.cpp
  core/sha256.cpp
  rib/rib_request.cpp
  rib/tokenizer.cpp
  rib/parser.cpp
  rib/params.cpp
  rib/scene_builder.cpp
  rib/builder_options.cpp
  rib/builder_transforms.cpp
  rib/builder_attributes.cpp
  rib/builder_geometry.cpp
  rib/builder_archives.cpp
  rib/scene_folder.cpp
  rib/builder_motion.cpp
  rib/scene_loader.cpp
  scene/camera.cpp
  scene/overrides.cpp
  geometry/shape.cpp
  geometry/quadric.cpp
  geometry/bilinear_patch.cpp
  geometry/bicubic_patch.cpp
  geometry/primvars.cpp
  geometry/triangulate.cpp
  geometry/polygon_mesh.cpp
  geometry/patch_mesh.cpp
  shading/light.cpp
  shading/illuminance.cpp
  shading/standard_surfaces.cpp
  reyes/tess_decision.cpp
  reyes/dice.cpp
  reyes/shade.cpp
  reyes/sample_buffer.cpp
  reyes/pixel_filter.cpp
  reyes/resolve.cpp
  reyes/frame_setup.cpp
  reyes/grid_cache.cpp
  reyes/bucket_renderer.cpp
  reyes/frame_renderer.cpp
  image/tile.cpp
  image/image_writer.cpp
  image/image_compare.cpp
  image/tile_codec.cpp
  bundle/manifest.cpp
  bundle/blob_store.cpp
  bundle/bundle_packer.cpp
)
target_include_directories(reyes_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(reyes_core PUBLIC glm::glm spdlog::spdlog TBB::tbb PkgConfig::OIIO ZLIB::ZLIB OpenSSL::Crypto)
target_compile_definitions(reyes_core PUBLIC GLM_FORCE_CXX17 REYES_VERSION="${PROJECT_VERSION}")
