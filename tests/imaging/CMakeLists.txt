# The tests draw their synthetic fluoroscopy with OpenCV.
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
evar_add_test(imaging opencv_core opencv_imgproc evar::phantom evar::io)

