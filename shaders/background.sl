/* background: a colour behind everything (RI spec 3.2, appendix A). */
imager background(color background = 1;)
{
    Ci += (1 - alpha) * background;
    Oi = 1;
    alpha = 1;
}
