# A project outside wtim that uses the installed package.
cmake_minimum_required(VERSION 3.25)
project(wtim_consumer LANGUAGES CXX)
find_package(wtim CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE wtim::firmware wtim::config wtim::io wtim::api)
