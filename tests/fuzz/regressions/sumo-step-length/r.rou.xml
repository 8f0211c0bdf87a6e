<routes>
<flow id="cars" type="car_t" begin="0" end="20" period="2" from="app" to="exit" departLane="random" departSpeed="max"/>
<flow id="cars_b" type="car_t" begin="1" end="21" period="2" from="exit_b" to="app_b" departLane="random" departSpeed="max"/>
</routes>
