# A code outside this project taking part in a coupled run: it knows only the installed package.
#   cmake -S tests/install/consumer -B B -DCMAKE_PREFIX_PATH=<install prefix> && cmake --build B
cmake_minimum_required(VERSION 3.20)
project(sphdem_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(sphdem_coupling 0.1 REQUIRED)
add_executable(toy_participant toy_participant.cpp)
target_link_libraries(toy_participant PRIVATE sphdem_coupling::participant)
