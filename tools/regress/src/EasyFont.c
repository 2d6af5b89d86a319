/* The two single-file libraries the plots use, compiled once in C (they are not
 * written for our C++ warning set): stb_image_write for PNG and stb_easy_font for
 * text, whose quads we turn into axis-aligned rectangles for the rasteriser. */
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>
#include <stb/stb_easy_font.h>

#include "EasyFont.h"

int takoTextRects(const char* text, float x, float y, float* rects, int maxRects) {
  static char buffer[16 * 4 * 2048];
  int quads = stb_easy_font_print(x, y, (char*)text, 0, buffer, (int)sizeof buffer);
  if (quads > maxRects) quads = maxRects;
  for (int q = 0; q < quads; ++q) {
    /* Each quad is four vertices of 16 bytes: x, y, z (floats) and an RGBA colour;
     * vertices 0 and 2 are opposite corners. */
    const float* v0 = (const float*)(buffer + (size_t)q * 64);
    const float* v2 = (const float*)(buffer + (size_t)q * 64 + 32);
    rects[4 * q + 0] = v0[0];
    rects[4 * q + 1] = v0[1];
    rects[4 * q + 2] = v2[0];
    rects[4 * q + 3] = v2[1];
  }
  return quads;
}

int takoTextWidth(const char* text) { return stb_easy_font_width((char*)text); }

int takoWritePng(const char* path, int width, int height, const unsigned char* rgb) {
  return stbi_write_png(path, width, height, 3, rgb, width * 3);
}
