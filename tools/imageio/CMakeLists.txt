# hakobu_imageio: host-only image files for hakobu (OpenCV underneath).
# YUV-PNG frames (EasyTrain convention R=Y, G=U=Cb, B=V=Cr), raw ERS-7
# layer-H band frames, conversion to and from the robot's band layout, and
# RGB images for people to look at.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
hakobu_host_library(hakobu_imageio SOURCES imageio.cpp DEPS hakobu_msg ${OpenCV_LIBS})
target_include_directories(hakobu_imageio SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
