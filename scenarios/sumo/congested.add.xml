<?xml version="1.0" encoding="UTF-8"?>
<!-- A bottleneck downstream of the bridge (roadworks on both exit platforms:
     15 km/h) backs stop-and-go queues onto the deck. -->
<additional>
    <variableSpeedSign id="exit_works" lanes="east_f_0 east_f_1 east_f_2 west_b_0 west_b_1 west_b_2">
        <step time="0" speed="4.17"/>
    </variableSpeedSign>
</additional>
