<?xml version="1.0" encoding="UTF-8"?>
<!-- The grid_mix demand without its courteous cars: the ordinary ones alone, for their
     time loss without the courteous cars (ordinary.sumocfg). The vType "courteous" is
     defined, no car has it. -->
<routes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/routes_file.xsd">
    <vType id="courteous" length="5.1" width="2.0" minGap="1.5" maxSpeed="5.0" color="0,0.6,1"/>
    <vType id="car" length="4.5" width="1.8" minGap="2.0" maxSpeed="8.0" accel="2.0" decel="4.5" sigma="0" speedDev="0"/>
    <trip id="car_0" type="car" depart="1.00" from="left1A1" to="C1right1" departLane="best" departSpeed="max"/>
    <trip id="car_4" type="car" depart="4.00" from="left1A1" to="C1right1" departLane="best" departSpeed="max"/>
    <trip id="car_1" type="car" depart="5.00" from="bottom1B0" to="B2top1" departLane="best" departSpeed="max"/>
    <trip id="car_5" type="car" depart="10.00" from="bottom1B0" to="B2top1" departLane="best" departSpeed="max"/>
    <trip id="car_2" type="car" depart="10.00" from="top0A2" to="A0bottom0" departLane="best" departSpeed="max"/>
    <trip id="car_3" type="car" depart="15.00" from="right2C2" to="A2left2" departLane="best" departSpeed="max"/>
</routes>
