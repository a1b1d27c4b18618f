# cmake -DINPUT=file -DOUTPUT=file.inc -P EmbedText.cmake: the bytes of INPUT as a C++ initializer
# list (`0x7b, 0x0a, ...`), for `const char text[] = { #include "file.inc" };`. Bytes rather than a
# string literal: a long literal trips -Woverlength-strings.
file(READ "${INPUT}" hex HEX)
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${hex}")
string(REGEX REPLACE "(0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,)" "\\1\n" bytes "${bytes}")
file(WRITE "${OUTPUT}.tmp" "${bytes}0x00\n")
file(COPY_FILE "${OUTPUT}.tmp" "${OUTPUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUTPUT}.tmp")
