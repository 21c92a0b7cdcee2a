# End-to-end tests of `polyskel polycube` and `polyskel check` on generated files.
set(PC_DIR ${CMAKE_CURRENT_BINARY_DIR}/polycube_inputs)
file(MAKE_DIRECTORY ${PC_DIR})
# A closed box (8 vertices, 12 triangles, outward), an open one, a non-manifold pair of boxes,
# an empty file, garbage, NaN coordinates and a quad-only file.
set(box_v "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n")
set(box_f "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n")
file(WRITE ${PC_DIR}/box.obj "${box_v}${box_f}")
file(WRITE ${PC_DIR}/open_box.obj "${box_v}f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\n")
file(WRITE ${PC_DIR}/empty.obj "")
file(WRITE ${PC_DIR}/garbage.off "this is not a mesh\n")
file(WRITE ${PC_DIR}/nan.obj "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n")
file(WRITE ${PC_DIR}/bad_index.obj "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")
# Two boxes sharing one vertex (vertex 7 of the first is vertex 1 of the second).
file(WRITE ${PC_DIR}/pinched.obj "${box_v}v 2 1 1\nv 2 2 1\nv 1 2 1\nv 1 1 2\nv 2 1 2\nv 2 2 2\nv 1 2 2\n${box_f}f 7 10 9\nf 7 11 10\nf 12 13 14\nf 12 14 15\nf 7 9 13\nf 7 13 12\nf 9 10 14\nf 9 14 13\nf 10 11 15\nf 10 15 14\nf 11 7 12\nf 11 12 15\n")
file(WRITE ${PC_DIR}/box_labels_bad.txt "0\n1\n7\n")

polyskel_add_cli_test(NAME polycube_box ARGS polycube ${PC_DIR}/box.obj -o ${PC_DIR}/out_box --json --stage labeling
                      PASS_REGEX "\"converged\": true")
polyskel_add_cli_test(NAME polycube_spot ARGS polycube ${PROJECT_SOURCE_DIR}/data/spot.obj -o ${PC_DIR}/out_spot
                      --stage labeling PASS_REGEX "valid and monotone")
# The default stage is the whole pipeline: labelling, PolyCube, map, hex mesh (hex.mesh written).
polyskel_add_cli_test(NAME polycube_box_hex ARGS polycube ${PC_DIR}/box.obj -o ${PC_DIR}/out_box_hex --json
                      --hex-count 300 PASS_REGEX "\"inverted_hexes\": 0,")
polyskel_add_cli_test(NAME check_box_labeling ARGS check ${PC_DIR}/box.obj ${PC_DIR}/out_box/labeling.txt --json
                      PASS_REGEX "\"valid\": true")
set_tests_properties(cli_check_box_labeling PROPERTIES DEPENDS cli_polycube_box)
foreach(bad empty garbage nan bad_index)
  set(ext obj)
  if(bad STREQUAL "garbage")
    set(ext off)
  endif()
  polyskel_add_cli_failure_test(NAME polycube_refuses_${bad} OUT_DIR ${PC_DIR}/out_${bad} EXPECT "error"
                                ARGS polycube ${PC_DIR}/${bad}.${ext} -o ${PC_DIR}/out_${bad})
endforeach()
polyskel_add_cli_failure_test(NAME polycube_refuses_open OUT_DIR ${PC_DIR}/out_open EXPECT "open"
                              ARGS polycube ${PC_DIR}/open_box.obj -o ${PC_DIR}/out_open)
polyskel_add_cli_failure_test(NAME polycube_refuses_nonmanifold OUT_DIR ${PC_DIR}/out_pinched EXPECT "manifold"
                              ARGS polycube ${PC_DIR}/pinched.obj -o ${PC_DIR}/out_pinched)
polyskel_add_cli_failure_test(NAME polycube_refuses_missing_file OUT_DIR ${PC_DIR}/out_missing EXPECT "not found"
                              ARGS polycube ${PC_DIR}/does_not_exist.obj -o ${PC_DIR}/out_missing)
polyskel_add_cli_failure_test(NAME polycube_refuses_bad_labeling OUT_DIR ${PC_DIR}/out_badlab EXPECT "labels"
                              ARGS polycube ${PC_DIR}/box.obj --labeling ${PC_DIR}/box_labels_bad.txt -o ${PC_DIR}/out_badlab)
