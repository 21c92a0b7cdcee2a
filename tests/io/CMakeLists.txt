polyskel_add_test(io
  SOURCES read_mesh_test.cpp write_mesh_test.cpp labels_io_test.cpp volume_io_test.cpp
  DEPS polyskel::io)

# CLI: `polyskel info` on generated good and bad files (written at configure time).
set(io_cli_dir ${CMAKE_CURRENT_BINARY_DIR}/cli_files)
file(WRITE ${io_cli_dir}/tetra.obj
  "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n")
file(WRITE ${io_cli_dir}/tetra.off
  "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n")
file(WRITE ${io_cli_dir}/points.xyz "0 0 0\n1 0 0\n0 1 0\n")
file(WRITE ${io_cli_dir}/empty.off "")
file(WRITE ${io_cli_dir}/garbage.obj "this is not a mesh\n")
file(WRITE ${io_cli_dir}/truncated.off "OFF\n4 4 0\n0 0 0\n1 0 0\n")
file(WRITE ${io_cli_dir}/nan.off "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n")
file(WRITE ${io_cli_dir}/out_of_range.obj "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n")
file(WRITE ${io_cli_dir}/unknown.abc "v 0 0 0\n")

polyskel_add_cli_test(NAME info_obj ARGS info ${io_cli_dir}/tetra.obj PASS_REGEX "genus 0")
polyskel_add_cli_test(NAME info_off_json ARGS info --json ${io_cli_dir}/tetra.off
                      PASS_REGEX "\"closed\": true")
polyskel_add_cli_test(NAME info_points ARGS info ${io_cli_dir}/points.xyz PASS_REGEX "vertices 3")

set(io_cli_out ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
polyskel_add_cli_failure_test(NAME info_empty OUT_DIR ${io_cli_out}/empty EXPECT "empty.off:"
                              ARGS info ${io_cli_dir}/empty.off)
polyskel_add_cli_failure_test(NAME info_garbage OUT_DIR ${io_cli_out}/garbage EXPECT "garbage.obj:1:"
                              ARGS info ${io_cli_dir}/garbage.obj)
polyskel_add_cli_failure_test(NAME info_truncated OUT_DIR ${io_cli_out}/truncated EXPECT "truncated"
                              ARGS info ${io_cli_dir}/truncated.off)
polyskel_add_cli_failure_test(NAME info_nan OUT_DIR ${io_cli_out}/nan EXPECT "nan.off:4: non-finite"
                              ARGS info ${io_cli_dir}/nan.off)
polyskel_add_cli_failure_test(NAME info_out_of_range OUT_DIR ${io_cli_out}/range EXPECT "out of range"
                              ARGS info ${io_cli_dir}/out_of_range.obj)
polyskel_add_cli_failure_test(NAME info_unknown_format OUT_DIR ${io_cli_out}/unknown EXPECT "unknown mesh format"
                              ARGS info ${io_cli_dir}/unknown.abc)
