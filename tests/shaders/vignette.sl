/* vignette: darken the image toward its corners (an imager). */
imager vignette(float strength = .6; float xres = 640, yres = 480;)
{
    point Pr = P;
    float x = xcomp(Pr) / xres - .5, y = ycomp(Pr) / yres - .5;
    float k = 1 - strength * (x * x + y * y) * 2;
    Ci *= clamp(k, 0, 1);
}
