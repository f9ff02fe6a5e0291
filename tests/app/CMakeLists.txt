# CLI tests: run the built `evardeploy` and check its exit status and message.
# evar_cli_test(NAME RC REGEX ARGS...)
set(_cli ${CMAKE_SOURCE_DIR}/tests/data/cli)
function(evar_cli_test name rc regex)
  add_test(NAME cli.${name}
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:evardeploy> "-DARGS=${ARGN}" -DEXPECT_RC=${rc}
                   "-DEXPECT_REGEX=${regex}" -P ${CMAKE_CURRENT_SOURCE_DIR}/run_cli.cmake
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endfunction()

evar_cli_test(help 0 "validate" --help)
evar_cli_test(version 0 "evardeploy [0-9]+\\.[0-9]+\\.[0-9]+" --version)
evar_cli_test(validate_ok 0 "4 triangles.*2 stents \\(main 2\\).*16×16 px, 16-bit, projection matrix.*valid:"
              validate ${_cli}/case_ok.json)
evar_cli_test(validate_demo 0 "12932 triangles.*4 stents \\(main 4\\).*256×256 px.*valid:"
              validate data/cases/demo/case.json)
# The three cases the issue names:
evar_cli_test(validate_misspelled_key 2
              "case_misspelled_key.json: views\\[0\\]\\.projecton_matrix: unknown key \\(did you mean \"projection_matrix\"\\?\\)"
              validate ${_cli}/case_misspelled_key.json)
evar_cli_test(validate_missing_image 2 "views\\[0\\]\\.image: file not found: [^ ]*view_missing\\.png"
              validate ${_cli}/case_missing_image.json)
evar_cli_test(validate_matrix_3x3 2
              "views\\[0\\]\\.projection_matrix\\[0\\]: expected a row of 4 numbers, found an array of 3 elements"
              validate ${_cli}/case_matrix_3x3.json)
# Problems found only by loading the referenced files:
evar_cli_test(validate_bad_device 2 "device_negative_diameter\\.json: stents\\[1\\]\\.diameter_mm: expected a positive number"
              validate ${_cli}/case_bad_device.json)
evar_cli_test(validate_behind_source 2 "views\\[0\\]: lumen point 0 lies behind the X-ray source"
              validate ${_cli}/case_behind_source.json)
evar_cli_test(validate_carm_size 2 "views\\[0\\]\\.carm expects a 32×16 image, found 16×16"
              validate ${_cli}/case_carm_size.json)
evar_cli_test(validate_no_file 2 "nonexistent\\.json: cannot open" validate ${_cli}/nonexistent.json)
evar_cli_test(validate_no_argument 2 "case is required" validate)
# Lumen and CT must share the LPS frame (the VMTK surface as published is in RAS):
evar_cli_test(validate_ct_lps 0 "157×393×34 voxels, spacing 0\\.879/0\\.879/1\\.500 mm.*valid:"
              validate ${_cli}/case_ct_lps.json)
evar_cli_test(validate_ct_ras 2 "the lumen surface .* does not lie inside the CT volume .*LPS"
              validate ${_cli}/case_ct_ras.json)
# vessel: segment and centerline on the VMTK aorta (LPS seeds: VMTK's lumen ends, flipped).
set(_aorta ../shared/data/vmtk-aorta)
evar_cli_test(centerline_aorta 0 "2 path\\(s\\) from the inlet.*path 1:.*-> "
              centerline ${_aorta}/aorta-surface.vtp -o ${CMAKE_BINARY_DIR}/cli_out/aorta_centerline.vtp)
evar_cli_test(segment_aorta 0 "threshold [0-9.]+; [0-9]+ voxels, [0-9]+ triangles -> "
              segment ${_aorta}/aorta.mha --seed=-221.4,-173.6,22.0 --seed=-234.8,-102.3,28.8 --seed=-210.7,-104.0,30.1
              -o ${CMAKE_BINARY_DIR}/cli_out/aorta_lumen.vtp)
evar_cli_test(segment_seed_outside 2 "seed 1 at \\(-221\\.4, -173\\.6, 120\\) mm is outside the CT"
              segment ${_aorta}/aorta.mha --seed=-221.4,-173.6,22.0 --seed=-221.4,-173.6,120 -o ${CMAKE_BINARY_DIR}/cli_out/x.vtp)
evar_cli_test(segment_seed_malformed 2 "--seed\\[1\\]: expected a point x,y,z in mm"
              segment ${_aorta}/aorta.mha --seed=-221.4,-173.6,22.0 --seed=1,2 -o ${CMAKE_BINARY_DIR}/cli_out/x.vtp)
# detect: a view given by a bare projection matrix has no detector size; an image of another
# size is told by the matrix's principal point (the demo's 256² camera, a 16² image), and a
# matrix for another pixel grid by focal length × pitch ≠ SID (1000 px × 0.3 mm ≠ 600 mm).
evar_cli_test(detect_wrong_image_size 2
              "views\\[0\\]\\.projection_matrix \\([^)]*view0\\.png\\): the camera's principal point \\(127\\.5, 127\\.5\\) px is not in the central 40 % of the 16 x 16 px image"
              detect ${_cli}/case_detect_wrong_size.json -o ${CMAKE_BINARY_DIR}/cli_out/detect_wrong_size)
evar_cli_test(detect_wrong_pitch 2
              "views\\[0\\]\\.projection_matrix .*focal length 1000 px × pixel_pitch_mm 0\\.3 = 300 mm, but source_to_detector_mm is 600"
              detect ${_cli}/case_detect_wrong_pitch.json -o ${CMAKE_BINARY_DIR}/cli_out/detect_wrong_pitch)
# detect: an empty image file is an error naming it (io), before anything is detected.
evar_cli_test(detect_empty_image 2 "view_empty\\.png: not a readable"
              detect ${_cli}/case_detect_empty_image.json -o ${CMAKE_BINARY_DIR}/cli_out/detect_empty)
