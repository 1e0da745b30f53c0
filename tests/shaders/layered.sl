/* layered: paint over primer: cellular spots, a user function with an output. */
void spots(point p; float density; output float amount; output color tint)
{
    point cell = point(floor(xcomp(p)), floor(ycomp(p)), floor(zcomp(p)));
    float r = float cellnoise(cell);
    amount = r < density ? 1 - smoothstep(.2, .45, distance(p, cell + point cellnoise(cell + 7))) : 0;
    tint = color cellnoise(cell + 13);
}

surface layered(float Ka = 1, Kd = .8, density = .4, scale = 5;)
{
    float amount;
    color tint;
    spots(transform("object", P) * scale, density, amount, tint);
    color Ct = mix(Cs, tint, amount);
    normal Nf = faceforward(normalize(N), I);
    Oi = Os;
    Ci = Os * Ct * (Ka * ambient() + Kd * diffuse(Nf));
}
