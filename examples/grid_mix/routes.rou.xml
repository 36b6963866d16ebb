<?xml version="1.0" encoding="UTF-8"?>
<!-- Demand of the grid_mix example (sorted by departure time, as SUMO reads it) on a 3 x 3
     grid made by netgenerate: ordinary cars (no random dawdling or speed factor) crossing
     the grid; cars of vType "courteous" that park (a parkingArea stop: parker_W stays,
     parker_S leaves again after the stop's duration by the exit its route ends on) or leave
     a space (inserted parked, departPos="stop", leaving at the stop's "until"); and one
     courteous car the plugin hands back to SUMO (no parking stop). -->
<routes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/routes_file.xsd">
    <vType id="courteous" length="5.1" width="2.0" minGap="1.5" maxSpeed="5.0" color="0,0.6,1"/>
    <vType id="car" length="4.5" width="1.8" minGap="2.0" maxSpeed="8.0" accel="2.0" decel="4.5" sigma="0" speedDev="0"/>

    <trip id="leaver_N" type="courteous" depart="0.00" departPos="stop" from="A2B2" to="C2right2">
        <stop parkingArea="P_A2B2_0_3" until="5"/>
    </trip>
    <trip id="leaver_E" type="courteous" depart="0.00" departPos="stop" from="C1C0" to="C0bottom2">
        <stop parkingArea="P_C1C0_0_6" until="15"/>
    </trip>
    <trip id="car_0" type="car" depart="1.00" from="left1A1" to="C1right1" departLane="best" departSpeed="max"/>
    <trip id="parker_W" type="courteous" depart="2.00" from="left1A1" to="A1B1">
        <stop parkingArea="P_A1B1_0_5" duration="10000"/>
    </trip>
    <trip id="car_4" type="car" depart="4.00" from="left1A1" to="C1right1" departLane="best" departSpeed="max"/>
    <trip id="car_1" type="car" depart="5.00" from="bottom1B0" to="B2top1" departLane="best" departSpeed="max"/>
    <trip id="parker_S" type="courteous" depart="8.00" from="bottom1B0" to="B2top1">
        <stop parkingArea="P_B0B1_0_4" duration="20"/>
    </trip>
    <trip id="car_5" type="car" depart="10.00" from="bottom1B0" to="B2top1" departLane="best" departSpeed="max"/>
    <trip id="car_2" type="car" depart="10.00" from="top0A2" to="A0bottom0" departLane="best" departSpeed="max"/>
    <trip id="courteous_through" type="courteous" depart="12.00" from="right0C0" to="A0left0"/>
    <trip id="car_3" type="car" depart="15.00" from="right2C2" to="A2left2" departLane="best" departSpeed="max"/>
</routes>
