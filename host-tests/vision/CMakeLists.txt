# Vision: colour tables, segmentation, line extraction.
#   vision_test       portable (host, ASan, qemu-mipsel): synthetic frames,
#                     loader errors, allocation count, bit-exact digests
#   vision_real_test  host only: the real ERS-7 frames (PNG via hakobu_imageio)
set(vision_test_sources color_table_test.cpp segment_test.cpp render.cpp alloc_count.cpp)
foreach(f lines_test.cpp lines_sliver_test.cpp digest_test.cpp)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${f})
    list(APPEND vision_test_sources ${f})
  endif()
endforeach()
hakobu_portable_test(vision_test SOURCES ${vision_test_sources} DEPS hakobu_vision)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/vision_object_test.cpp AND TARGET hakobu_vision_object)
  hakobu_portable_test(vision_object_test SOURCES vision_object_test.cpp vision_object_head_test.cpp render.cpp alloc_count.cpp
                       DEPS hakobu_vision_object hakobu_config)
  if(HAKOBU_SANITIZE)
    # The object is robot code, built without RTTI: UBSan's vptr checks
    # need its typeinfo.
    target_compile_options(vision_object_test PRIVATE -fno-sanitize=vptr)
  endif()
endif()
if(TARGET hakobu_imageio)
  hakobu_host_test(vision_real_test SOURCES real_frames_test.cpp DEPS hakobu_vision hakobu_imageio)
  if(TARGET hakobu AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.cpp)
    hakobu_host_test(vision_cli_test SOURCES cli_test.cpp DEPS hakobu_imageio)
    target_compile_definitions(vision_cli_test PRIVATE HAKOBU_CLI="$<TARGET_FILE:hakobu>")
    add_dependencies(vision_cli_test hakobu)
  endif()
endif()

# The pipeline for instruction counting under qemu (make bench, tools/bench/vision.sh).
add_executable(bench_vision_insns bench_vision_insns.cpp render.cpp)
target_compile_options(bench_vision_insns PRIVATE ${HAKOBU_WARNINGS})
target_link_libraries(bench_vision_insns PRIVATE hakobu_vision)

# The host side of the vision benchmark: OpenCV reference, timing, accuracy.
if(TARGET hakobu_imageio)
  add_executable(bench_vision_opencv bench_vision_opencv.cpp render.cpp)
  target_compile_options(bench_vision_opencv PRIVATE ${HAKOBU_WARNINGS})
  target_compile_definitions(bench_vision_opencv PRIVATE HAKOBU_SHARED_DATA="${HAKOBU_SHARED_DATA}")
  target_link_libraries(bench_vision_opencv PRIVATE hakobu_vision hakobu_imageio)
endif()
