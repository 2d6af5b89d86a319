#pragma once
/* C wrappers around stb_easy_font and stb_image_write (EasyFont.c). */
#ifdef __cplusplus
extern "C" {
#endif

/* Rectangles (x0, y0, x1, y1 in pixels, y down) that draw `text` with its top-left at
 * (x, y); returns how many were written (at most maxRects). Not thread-safe. */
int takoTextRects(const char* text, float x, float y, float* rects, int maxRects);
/* The width of `text` in pixels. */
int takoTextWidth(const char* text);
/* Writes an RGB image (rows top to bottom) as PNG; non-zero on success. */
int takoWritePng(const char* path, int width, int height, const unsigned char* rgb);

#ifdef __cplusplus
}
#endif
